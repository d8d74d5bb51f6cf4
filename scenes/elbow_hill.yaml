# The elbow model with physiological Hill-type muscles (law hill-flv: Thelen 2003, as
# OpenSim's Thelen2003Muscle) instead of the paper's weak linear-Hill fit; same bodies,
# joints and neurons (paths refitted below; excitation = neuron voltage mapped linearly from -100 mV
# (rest, 0) to -40 mV (1): 27 nA gives 0.45).
#
# Maximum isometric forces, optimal fibre lengths and pennation of the elbow muscles (both
# biceps, brachialis, brachioradialis, triceps, anconeus): MoBL-ARMS (Saul et al. 2015, Comput
# Methods Biomech Biomed Engin 18:1445; the successor of Holzbaur, Murray & Delp 2005), as its
# OpenSim file gives them (aikkala/O2MConverter@2de87a03dda6410f0c9af8e49d2f51279fe4dfc9:
# models/opensim/MoBL_ARMS_OpenSim_tutorial_33/ModelFiles/MoBL_ARMS_model_for_opensim.osim):
#   biceps_radius   BIClong   624.3 -> 525.1 N   0.1157 m
#   biceps_ulna     BICshort  435.56 -> 316.8 N  0.1321 m
#   brachialis      BRA       987.26 -> 1177.37 N  0.0858 m
#   triceps         TRIlong 771.8 + TRIlat 717.5 + TRImed 717.5 = 2206.8 N (was arm26's 2047.12),
#                   TRIlat's and TRImed's 0.1138 m and 9 deg (unchanged)
#   anconeus        ANC       262.9 -> 283.2 N,  0.0259 -> 0.027 m
#   brachioradialis BRD       272.5 -> 276.0 N,  0.1020 -> 0.1726 m
# (before: OpenSim arm26 for biceps, brachialis and triceps, MyoSuite's MyoArm for anconeus and
# brachioradialis; one source now, the only one read here with all of them). Unchanged:
#   supinator       MyoArm SUP 339.1 N (0.0363 m shortened to 0.030 m: longer than our path)
#   pronator_teres  557.2 N 0.0492 m 10 deg, pronator_quadratus 284.7 N 0.0282 m 10 deg: MoBL's
#                   (and DAS4's) values already
# Tendon slack lengths are refitted, not copied: our paths start on the humerus (no scapula)
# and are shorter than OpenSim's.
# * The six elbow muscles: FITTED to the maximum isometric flexion and extension moments of Amis
#   et al. as reproduced in Holzbaur et al. 2005 Fig. 5A (tests/data/published/
#   holzbaur2005_fig5a_max_isometric_moments.csv; Buchanan et al.'s curve in the same file is held
#   out) by tests/tools/fit_strength.py: least squares of the relative error, pulled into the
#   25 % band, with the relaxed arm hanging near full extension, passive and relaxed moments below
#   0.9 N m from 30 to 120 deg, and every fibre between 0.40 lopt (where MoBL-ARMS' own active
#   force-length curve reaches zero) and 1.63 lopt (arm26's longest) over the range, as penalties
#   (not hard bounds: the four shortest fibres end at 0.393-0.394 lopt). The fitted
#   operating ranges (fibre / lopt, rigid tendon, flexion 0-145 deg at neutral and pronation
#   -85..85 deg at 90 deg): biceps_radius 0.39-1.18, biceps_ulna 0.39-1.11, brachialis 0.39-1.06,
#   brachioradialis 0.39-1.16 (each longest at full extension), triceps 0.66-1.11, anconeus
#   0.45-1.30 (longest at full flexion). Against Amis 15 of 19 points agree within 25 %
#   (tests/test_published_arm.c lists the rest with their reasons).
# * Supinator and pronators: the earlier rule, 1.0 lopt where the muscle is longest over that
#   range (tests/tools/tendon_slack_lengths.py):
#   l_ts = L_path,max - sqrt((lopt)^2 - (lopt sin(pennation))^2)
# The relaxed arm hangs at 0.7 deg under gravity, and the relaxed (1 % activation) and passive
# elbow moments stay below 1 N m from 30 to 120 deg (issue 13; the earlier fit, optimal length at
# 90 deg held the relaxed arm at 68 deg). tests/test_physio_arm.c checks these numbers.
include: elbow.yaml
model:
  muscle_defaults:
    law: hill-flv
  muscles:
    supinator: {law: hill-flv, hill_flv: {max_isometric_force: 339.1, optimal_fiber_length: 0.030, tendon_slack_length: 0.0160, pennation_deg: 0}}
    pronator_teres: {law: hill-flv, hill_flv: {max_isometric_force: 557.2, optimal_fiber_length: 0.0492, tendon_slack_length: 0.0813, pennation_deg: 10.0}}
    pronator_quadratus: {law: hill-flv, hill_flv: {max_isometric_force: 284.7, optimal_fiber_length: 0.0282, tendon_slack_length: 0.0149, pennation_deg: 10.0}}

    # Paths: elbow.yaml's, refitted here for this model (issue 13 item 7) to the moment arms of
    # Pigeon, Yahia & Feldman 1996 (tests/data/published/pigeon1996_elbow_moment_arms.csv) and
    # validated on Murray, Delp & Buchanan 1995 Fig. 4 (murray1995_fig4_moment_arms.csv), which
    # the fit did not use; tests/tools/fit_moment_arms.py is the grid search (RMS to Pigeon every
    # 5 deg over 0-140 deg; every candidate passes `elbowsim check`). elbow.yaml's paths stay the
    # paper model's. Humeral wraps about the flexion axis stand for the anterior capsule and the
    # brachialis belly under the flexors: the distal humerus is 8.6-10 mm from the axis
    # (meshes/humerus.obj), the wraps at most 15 mm (5 mm of soft tissue, as
    # model.checks.wrap_to_bone_mm). Lists replace elbow.yaml's (a muscle's other keys merge).
    # Old -> new values and what each was fitted to are in the comments (reference frame, m).
    biceps_radius:
      law: hill-flv
      hill_flv: {max_isometric_force: 525.1, optimal_fiber_length: 0.1157, tendon_slack_length: 0.2177, pennation_deg: 0}
      path:
        - {body: humerus, point: [0.013, 0.300, 0.012]}
        # via [0.017, 0.115, 0.006] -> [0.035, 0.090, 0.006]: the belly over the brachialis,
        # 2-3 cm in front of the shaft; fitted to Pigeon's BB (RMS 0.17 cm)
        - {body: humerus, point: [0.035, 0.090, 0.006]}
        # insertion y -0.047 -> -0.049: 2 mm distal on the radial tuberosity (Pigeon BB)
        - {body: radius, point: [0.0098, -0.049, 0.0073]}
      wrap:
        # new: over the anterior distal humerus (radius 15 mm about the flexion axis), so the
        # tendon keeps Pigeon's 1.47 cm at full extension (was 0.39 cm)
        - {body: humerus, center: [0.0, 0.0, 0.0], axis: [0, 0, 1], radius: 0.015, after_point: 1, side: -1}
        # radial neck: radius 7 -> 5 mm (Pigeon BB near extension; the neck is 5-8 mm)
        - {body: radius, center: [0.0, -0.040, 0.0092], axis: [0.0, 0.228, 0.016], radius: 0.005,
           after_point: 1, side: 1}
    biceps_ulna:
      law: hill-flv
      hill_flv: {max_isometric_force: 316.8, optimal_fiber_length: 0.1321, tendon_slack_length: 0.1930, pennation_deg: 0}
      path:
        - {body: humerus, point: [0.012, 0.290, -0.012]}
        # via x 0.018 -> 0.015 (Pigeon BB)
        - {body: humerus, point: [0.015, 0.110, -0.004]}
        # insertion y -0.045 -> -0.049: 4 mm distal along the aponeurosis (Pigeon BB at 135 deg)
        - {body: ulna, point: [0.010, -0.049, -0.012]}
      wrap:
        # new: the same 15 mm anterior humeral wrap as the long head (Pigeon BB near extension)
        - {body: humerus, center: [0.0, 0.0, 0.0], axis: [0, 0, 1], radius: 0.015, after_point: 1, side: -1}
    brachialis:
      law: hill-flv
      hill_flv: {max_isometric_force: 1177.37, optimal_fiber_length: 0.0858, tendon_slack_length: 0.0245, pennation_deg: 0}
      path:
        # origin [0.006, 0.117, 0.005] -> [0.002, 0.082, 0.005]: 3.5 cm distal on the anterior
        # distal humerus (its origin is the distal half); fitted to Pigeon's BS (RMS 0.08 cm)
        - {body: humerus, point: [0.002, 0.082, 0.005]}
        - {body: ulna, point: [0.0015, -0.0321, -0.0075]}
      wrap:
        # radius 14 -> 8 mm, centre [0, 0, 0] -> [0, 0.004, 0] (the capsule over the trochlea):
        # Pigeon's 0.55 cm at full extension (was 1.40)
        - {body: humerus, center: [0.0, 0.004, 0.0], axis: [0, 0, 1], radius: 0.008, after_point: 0, side: -1}
    triceps:
      law: hill-flv
      hill_flv: {max_isometric_force: 2206.8, optimal_fiber_length: 0.1138, tendon_slack_length: 0.0849, pennation_deg: 9.0}
      path:
        - {body: humerus, point: [-0.012, 0.164, 0.012]}
        - {body: humerus, point: [-0.030, 0.064, 0.000]}
        # via [-0.024, 0.023, 0] -> [-0.022, 0.025, 0] (Pigeon TB, RMS 0.09 cm)
        - {body: humerus, point: [-0.022, 0.025, 0.000]}
        # insertion x -0.021 -> -0.025: on the olecranon's posterior surface, Pigeon's 2.33 cm at
        # full extension (was 1.40)
        - {body: ulna, point: [-0.025, 0.012, -0.008]}
      wrap:
        # radius 16 -> 14 mm: Pigeon's 1.6 cm in deep flexion (was 1.84 at 135 deg)
        - {body: humerus, center: [-0.003, -0.0015, 0.0], axis: [0, 0, 1], radius: 0.014,
           after_point: 2, side: 1}
    anconeus:
      law: hill-flv
      hill_flv: {max_isometric_force: 283.2, optimal_fiber_length: 0.027, tendon_slack_length: 0.0302, pennation_deg: 0}
      path:
        # origin x -0.008 -> -0.006 (2 mm onto the lateral epicondyle's back) and insertion
        # [-0.016, -0.030, 0] -> [-0.018, -0.034, 0] (4 mm distal on the olecranon's lateral
        # face): Pigeon's AN at every test angle at least 0.05 cm inside the band (RMS 0.06 cm;
        # the RMS-best path, 0.05 cm, left full extension outside: 0.76 against 0.53 cm)
        - {body: humerus, point: [-0.006, 0.003, 0.017]}
        - {body: ulna, point: [-0.018, -0.034, 0.000]}
      wrap:
        # radius 6 -> 9 mm, centre [-0.003, -0.0015, 0] -> [0.002, -0.002, 0] (over the
        # capitulum's back): the arm rises with flexion to Pigeon's 1.05 cm at 135 deg (was 0.57)
        - {body: humerus, center: [0.002, -0.002, 0.0], axis: [0, 0, 1], radius: 0.009, after_point: 0, side: 1}
    # brachioradialis: refitted with MoBL-ARMS' optimal fibre length 0.1726 m (MyoArm's 0.102 m
    # could not shorten over the fitted path's 13 cm of excursion): origin [-0.002, 0.075, 0.022]
    # -> [-0.003, 0.080, 0.022] (5 mm up the lateral supracondylar ridge), radial via x 0.012 ->
    # 0.025 (the belly in front of the radius), a new 15 mm anterior humeral wrap as the biceps':
    # Pigeon's BR within the band at every test angle, 1.47 cm at full extension (was 0.89),
    # RMS 0.20 cm (tests/tools/fit_moment_arms.py, ranked by the test's band, which spans Pigeon
    # and Murray: Murray is used here, not held out; 0 and 15 deg are below Pigeon - 0.2 cm)
    brachioradialis:
      law: hill-flv
      hill_flv: {max_isometric_force: 276.0, optimal_fiber_length: 0.1726, tendon_slack_length: 0.1176, pennation_deg: 0}
      path:
        - {body: humerus, point: [-0.003, 0.080, 0.022]}
        - {body: radius, point: [0.025, -0.120, 0.030]}
        - {body: radius, point: [0.004, -0.232, 0.030]}
      wrap:
        - {body: humerus, center: [0.0, 0.0, 0.0], axis: [0, 0, 1], radius: 0.015, after_point: 0, side: -1}
