# flattened from scenes/biceps_impulse.yaml
model:
  bodies:
    humerus:
      mesh: ../meshes/humerus.obj
      mass: 2.0325
      com: [0.0, 0.116, -0.005]
      inertia: [0.011946, 0.004121, 0.013409, 0, 0, 0]
    ulna:
      mesh: ../meshes/ulna.obj
      mass: 0.6075
      com: [0.0, -0.114, -0.007]
      inertia: [0.002962, 0.000618, 0.003213, 0, 0, 0]
    radius:
      mesh: ../meshes/radius.obj
      mass: 0.6075
      com: [0.0, -0.133, 0.02]
      inertia: [0.002962, 0.000618, 0.003213, 0, 0, 0]
    hand:
      mesh: ../meshes/hand.obj
      weld_to: radius
      mass: 0.4575
      com: [0.0, -0.323, 0.008]
      inertia: [0.000892, 0.000547, 0.00134, 0, 0, 0]
      color: [0.93, 0.8, 0.7]
  elbow:
    humerus: humerus
    ulna: ulna
    radius: radius
    humeroulnar: ball_amotor
    trochlea: [0.0, 0.0, -0.01]
    capitulum: [0.0, 0.0, 0.012]
    druj: [0.0, -0.228, -0.004]
    mesh_pronation_deg: -90
    flexion_limits_deg: [0, 145]
    pronation_limits_deg: [-85, 85]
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
  muscle_defaults:
    law: linear-hill
    linear_hill:
      kse: 1000
      kpe: 200
      damping: 120
      max_tension: 100
      rest_length: 0
      l_width: 0
      stimulus_tension: {x_offset_mV: -40, amplitude: 1000, steepness_per_V: 150, y_offset: 0, use_limits: true,
        lower_limit_mV: -100, lower_output: 0, upper_limit_mV: 0, upper_output: 1000}
  muscles:
    biceps_radius:
      neuron: biceps_radius_mn
      path:
      - body: humerus
        point: [0.013, 0.3, 0.012]
      - body: humerus
        point: [0.017, 0.115, 0.006]
      - body: radius
        point: [0.0098, -0.04, 0.0073]
      wrap:
      - body: radius
        center: [0.0, -0.04, 0.0092]
        axis: [0.0, 0.228, 0.016]
        radius: 0.007
        after_point: 1
        side: 1
    biceps_ulna:
      neuron: biceps_ulna_mn
      path:
      - body: humerus
        point: [0.012, 0.29, -0.012]
      - body: humerus
        point: [0.018, 0.11, -0.004]
      - body: ulna
        point: [0.01, -0.045, -0.012]
    brachialis:
      neuron: brachialis_mn
      path:
      - body: humerus
        point: [0.004, 0.117, 0.005]
      - body: humerus
        point: [0.013, 0.04, 0.0]
      - body: ulna
        point: [0.008, -0.026, -0.008]
    triceps:
      neuron: triceps_mn
      path:
      - body: humerus
        point: [-0.012, 0.164, 0.012]
      - body: humerus
        point: [-0.03, 0.064, 0.0]
      - body: humerus
        point: [-0.024, 0.023, 0.0]
      - body: ulna
        point: [-0.021, 0.012, -0.008]
      wrap:
      - body: humerus
        center: [-0.003, -0.0015, 0.0]
        axis: [0, 0, 1]
        radius: 0.016
        after_point: 2
        side: 1
    anconeus:
      neuron: anconeus_mn
      path:
      - body: humerus
        point: [-0.016, 0.022, 0.022]
      - body: ulna
        point: [-0.02, -0.028, -0.002]
      wrap:
      - body: humerus
        center: [-0.003, -0.0015, 0.0]
        axis: [0, 0, 1]
        radius: 0.012
        after_point: 0
        side: 1
    brachioradialis:
      neuron: brachioradialis_mn
      path:
      - body: humerus
        point: [-0.002, 0.075, 0.022]
      - body: radius
        point: [0.012, -0.12, 0.03]
      - body: radius
        point: [0.004, -0.232, 0.03]
    supinator:
      neuron: supinator_mn
      path:
      - body: ulna
        point: [-0.016, -0.035, 0.004]
      - body: radius
        point: [-0.0085, -0.055, 0.0166]
      wrap:
      - body: radius
        center: [0.0, -0.0456, 0.0088]
        axis: [0.0, 0.228, 0.016]
        radius: 0.008
        after_point: 0
        side: 1
    pronator_teres:
      neuron: pronator_teres_mn
      path:
      - body: humerus
        point: [0.004, 0.01, -0.036]
      - body: ulna
        point: [0.0085, -0.034, -0.014]
      - body: radius
        point: [-0.0075, -0.11, 0.025]
      wrap:
      - body: radius
        center: [0.0, -0.09, 0.0057]
        axis: [0.0, 0.228, 0.016]
        radius: 0.009
        after_point: 1
        side: -1
    pronator_quadratus:
      neuron: pronator_quadratus_mn
      path:
      - body: ulna
        point: [-0.004, -0.205, -0.014]
      - body: radius
        point: [0.01, -0.21, 0.022]
      wrap:
      - body: ulna
        center: [0.0, -0.208, -0.0026]
        axis: [0.0, 0.228, 0.016]
        radius: 0.009
        after_point: 0
        side: -1
experiment:
  duration: 12
  timestep: 0.001
  gravity: [0, 0, 0]
  initial: {flexion_deg: 90, pronation_deg: 0}
  stimuli:
    biceps_radius_27nA: {neuron: biceps_radius_mn, amplitude_nA: 27, start: 0, end: 5}
    biceps_ulna_27nA: {neuron: biceps_ulna_mn, amplitude_nA: 27, start: 0, end: 5}
output: {root: out, record_every: 10}
