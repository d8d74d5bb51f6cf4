# The elbow model of the paper (section V): humerus, ulna, radius and hand as rigid bodies,
# the humeroradial and distal radioulnar balls, the humeroulnar ball plus the angular-motor
# constraint of eq. (6), and the nine elbow muscles as AnimatLab linear-Hill actuators, each
# driven by its own non-spiking motor neuron. Experiment scenes include this file and
# override what they change.
#
# Frame (reference pose = the meshes' anatomical position: elbow extended, forearm
# supinated): x anterior, y superior, z lateral (right arm); metres; origin on the
# flexion axis. Landmarks: meshes/landmarks.txt.
#
# Each bone's `landmarks` (used by `elbowsim register` to map this model onto other bones)
# are meshes/landmarks.txt's, plus four placed from the joint centres and joint radii there:
# trochlear_notch_centre = the trochlea centre (the notch wraps round it); radial_notch_centre
# = the radial head centre moved medially by its radius + the 1.2 mm joint gap; ulnar_notch_centre
# = the ulnar head centre moved laterally by its radius + the gap; lesser_tubercle = the most
# anterior point of the humerus' lesser tubercle (tools/meshgen.c's ellipsoid).
model:
  bodies:
    # Segment masses and inertias (kg, kg m^2, about the COM, body axes = reference axes)
    # from Rajagopal et al. 2016 (shared/reference/elbow-bodies.csv): the bone meshes give
    # the shape, the segments (bone + soft tissue) give the mass. Forearm + hand = 1.6725 kg.
    humerus:
      mesh: ../meshes/humerus.obj
      landmarks:
        trochlea_centre: [0.0, 0.0, -0.010]
        capitulum_centre: [0.0, 0.0, 0.012]
        medial_epicondyle: [0.0, 0.005, -0.035]
        lateral_epicondyle: [0.0, 0.005, 0.030]
        humeral_head_centre: [-0.005, 0.280, -0.008]
        lesser_tubercle: [0.019, 0.262, -0.002]
      mass: 2.0325
      com: [0.0, 0.116, -0.005]
      inertia: [0.011946, 0.004121, 0.013409, 0, 0, 0]
    ulna:
      mesh: ../meshes/ulna.obj
      landmarks:
        olecranon_tip: [-0.020, 0.020, -0.010]
        coronoid_tip: [0.012, -0.010, -0.010]
        trochlear_notch_centre: [0.0, 0.0, -0.010]
        radial_notch_centre: [0.0, -0.018, -0.0002]
        ulnar_head_centre: [0.0, -0.228, -0.004]
        ulnar_styloid_tip: [-0.004, -0.242, -0.008]
      mass: 0.6075
      com: [0.0, -0.114, -0.007]
      inertia: [0.002962, 0.000618, 0.003213, 0, 0, 0]
    radius:
      mesh: ../meshes/radius.obj
      landmarks:
        radial_head_centre: [0.0, -0.018, 0.012]
        radial_tuberosity: [0.006, -0.040, 0.008]
        ulnar_notch_centre: [0.0, -0.228, 0.0052]
        distal_radius_centre: [0.0, -0.236, 0.020]
        radial_styloid_tip: [0.0, -0.250, 0.030]
      mass: 0.6075
      com: [0.0, -0.133, 0.020]
      inertia: [0.002962, 0.000618, 0.003213, 0, 0, 0]
    hand:
      mesh: ../meshes/hand.obj
      weld_to: radius          # the wrist is not a joint in this model
      mass: 0.4575
      com: [0.0, -0.323, 0.008]
      inertia: [0.000892, 0.000547, 0.00134, 0, 0, 0]
      color: [0.93, 0.80, 0.70]
  elbow:
    humerus: humerus
    ulna: ulna
    radius: radius
    humeroulnar: ball_amotor   # the paper's ball + eq. (6); 'hinge' is the equivalent alternative
    trochlea: [0.0, 0.0, -0.010]
    capitulum: [0.0, 0.0, 0.012]
    druj: [0.0, -0.228, -0.004]
    mesh_pronation_deg: -90    # the meshes are drawn fully supinated; 0 = neutral (thumb forward)
    flexion_limits_deg: [0, 145]
    pronation_limits_deg: [-85, 85]

  # One motor neuron per actuator: AnimatLab's arm-tutorial non-spiking neuron
  # (rest -100 mV, tau 100 ms, 1 MOhm), so 27 nA settles at -73 mV.
  neurons:
    biceps_radius_mn: {rest_potential_mV: -100, time_constant_ms: 100}
    biceps_ulna_mn: {rest_potential_mV: -100, time_constant_ms: 100}
    brachialis_mn: {rest_potential_mV: -100, time_constant_ms: 100}
    triceps_mn: {rest_potential_mV: -100, time_constant_ms: 100}
    anconeus_mn: {rest_potential_mV: -100, time_constant_ms: 100}
    brachioradialis_mn: {rest_potential_mV: -100, time_constant_ms: 100}
    supinator_mn: {rest_potential_mV: -100, time_constant_ms: 100}
    pronator_teres_mn: {rest_potential_mV: -100, time_constant_ms: 100}
    pronator_quadratus_mn: {rest_potential_mV: -100, time_constant_ms: 100}

  # The paper's fitted muscle (Kse 1000 N/m, Kpe 200 N/m, B 120 N s/m) with AnimatLab's arm
  # stimulus-tension curve; rest length = the initial path length (0 = automatic).
  muscle_defaults:
    law: linear-hill
    linear_hill:
      kse: 1000
      kpe: 200
      damping: 120
      max_tension: 100
      rest_length: 0
      l_width: 0
      stimulus_tension: {x_offset_mV: -40, amplitude: 1000, steepness_per_V: 150, y_offset: 0,
                         use_limits: true, lower_limit_mV: -100, lower_output: 0,
                         upper_limit_mV: 0, upper_output: 1000}

  # Paths: origin, via points, insertion, on the shipped meshes (reference frame). Humerus
  # points follow OpenSim arm26 / MoBL (shifted to this frame's elbow origin); forearm
  # points sit on the shipped meshes' landmarks.
  muscles:
    biceps_radius:              # long head: supraglenoid region -> radial tuberosity
      neuron: biceps_radius_mn
      path:
        - {body: humerus, point: [0.013, 0.300, 0.012]}
        - {body: humerus, point: [0.017, 0.115, 0.006]}
        - {body: radius, point: [0.0098, -0.047, 0.0073]}
      wrap:                     # the tendon winds round the radial neck as the forearm pronates
        - {body: radius, center: [0.0, -0.040, 0.0092], axis: [0.0, 0.228, 0.016], radius: 0.007,
           after_point: 1, side: 1}
    biceps_ulna:                # short head: coracoid region -> bicipital aponeurosis on the ulna
      neuron: biceps_ulna_mn
      path:
        - {body: humerus, point: [0.012, 0.290, -0.012]}
        - {body: humerus, point: [0.018, 0.110, -0.004]}
        - {body: ulna, point: [0.010, -0.045, -0.012]}
    brachialis:                 # anterior distal humerus -> ulnar tuberosity, over the front of the distal humerus
      neuron: brachialis_mn
      path:
        - {body: humerus, point: [0.006, 0.117, 0.005]}
        - {body: ulna, point: [0.0015, -0.0321, -0.0075]}
      wrap:                     # the belly over the anterior distal humerus and joint capsule (issue 13)
        - {body: humerus, center: [0.0, 0.0, 0.0], axis: [0, 0, 1], radius: 0.014, after_point: 0, side: -1}
    triceps:                    # posterior humerus -> olecranon, over the distal humerus
      neuron: triceps_mn
      path:
        - {body: humerus, point: [-0.012, 0.164, 0.012]}
        - {body: humerus, point: [-0.030, 0.064, 0.000]}
        - {body: humerus, point: [-0.024, 0.023, 0.000]}
        - {body: ulna, point: [-0.021, 0.012, -0.008]}
      wrap:
        - {body: humerus, center: [-0.003, -0.0015, 0.0], axis: [0, 0, 1], radius: 0.016,
           after_point: 2, side: 1}
    anconeus:                   # lateral epicondyle (posterior) -> lateral olecranon / proximal ulna
      neuron: anconeus_mn
      path:
        - {body: humerus, point: [-0.008, 0.003, 0.017]}
        - {body: ulna, point: [-0.016, -0.030, 0.000]}
      wrap:
        - {body: humerus, center: [-0.003, -0.0015, 0.0], axis: [0, 0, 1], radius: 0.006,
           after_point: 0, side: 1}
    brachioradialis:            # lateral supracondylar ridge -> radial styloid base
      neuron: brachioradialis_mn
      path:
        - {body: humerus, point: [-0.002, 0.075, 0.022]}
        - {body: radius, point: [0.012, -0.120, 0.030]}
        - {body: radius, point: [0.004, -0.232, 0.030]}
    supinator:                  # supinator crest of the ulna -> lateral radius, round its neck
      neuron: supinator_mn
      path:
        - {body: ulna, point: [-0.016, -0.035, 0.004]}
        - {body: radius, point: [-0.0085, -0.055, 0.0166]}
      wrap:
        - {body: radius, center: [0.0, -0.0456, 0.0088], axis: [0.0, 0.228, 0.016], radius: 0.008,
           after_point: 0, side: 1}
    pronator_teres:             # medial epicondyle + coronoid -> mid-lateral radius, over its front
      neuron: pronator_teres_mn
      path:
        - {body: humerus, point: [0.004, 0.010, -0.036]}
        - {body: ulna, point: [0.0085, -0.034, -0.014]}
        - {body: radius, point: [-0.0075, -0.110, 0.025]}
      wrap:
        - {body: radius, center: [0.0, -0.09, 0.0057], axis: [0.0, 0.228, 0.016], radius: 0.009,
           after_point: 1, side: -1}
    pronator_quadratus:         # distal ulna (medial) -> distal anterior radius, over the front of the ulna
      neuron: pronator_quadratus_mn
      path:
        - {body: ulna, point: [-0.004, -0.205, -0.0140]}
        - {body: radius, point: [0.010, -0.210, 0.022]}
      wrap:
        - {body: ulna, center: [0.0, -0.208, -0.0026], axis: [0.0, 0.228, 0.016], radius: 0.009,
           after_point: 0, side: -1}

experiment:
  duration: 2
  timestep: 0.001
  gravity: [0, -9.81, 0]
  initial: {flexion_deg: 90, pronation_deg: 0}

output:
  root: out
