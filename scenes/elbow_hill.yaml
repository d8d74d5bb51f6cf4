# The elbow model with physiological Hill-type muscles (law hill-flv: Thelen 2003, as
# OpenSim's Thelen2003Muscle) instead of the paper's weak linear-Hill fit; same bodies,
# joints, paths and neurons (excitation = neuron voltage mapped linearly from -100 mV
# (rest, 0) to -40 mV (1): 27 nA gives 0.45).
#
# Maximum isometric forces and optimal fibre lengths (shared/reference/elbow-muscles.csv):
#   biceps_radius  arm26 BIClong     624.3 N  0.1157 m
#   biceps_ulna    arm26 BICshort    435.6 N  0.1321 m
#   brachialis     arm26 BRA         987.3 N  0.0858 m
#   triceps        arm26 TRIlong+lat+med 2047.1 N, TRIlat's 0.1138 m and 9 deg pennation
#   anconeus       MyoArm ANC        262.9 N  0.0259 m
#   brachioradialis MyoArm BRD       272.5 N  0.1020 m
#   supinator      MyoArm SUP        339.1 N  (0.0363 m shortened to 0.030 m: longer than our path)
#   pronator_teres DAS4 PT (Holzbaur) 557.2 N 0.0492 m, 10 deg
#   pronator_quadratus DAS4 PQ (Holzbaur) 284.7 N 0.0282 m, 10 deg
# Tendon slack lengths are refitted, not copied: our paths start on the humerus (no
# scapula) and are shorter than OpenSim's. Each is set so that the fibre (rigid tendon) is at
# a chosen length where the muscle is longest over the elbow's range (flexion 0-145 deg at
# neutral, pronation -85..85 deg at 90 deg flexion): elbow flexors (both biceps, brachialis,
# brachioradialis) 1.2 lopt at full extension, triceps and anconeus 1.1 lopt at full flexion,
# supinator and pronators 1.0 lopt at their longest:
#   l_ts = L_path,max - sqrt((lambda lopt)^2 - (lopt sin(pennation))^2)
# (issue 13: the relaxed arm then hangs at 11 deg under gravity, and the relaxed (1 %
# activation) and passive elbow moments stay below 1 N m; the earlier fit, optimal length at
# 90 deg, held the relaxed arm at 68 deg). tests/test_physio_arm.c checks these numbers.
include: elbow.yaml
model:
  muscle_defaults:
    law: hill-flv
  muscles:
    biceps_radius: {law: hill-flv, hill_flv: {max_isometric_force: 624.3, optimal_fiber_length: 0.1157, tendon_slack_length: 0.2089, pennation_deg: 0}}
    biceps_ulna: {law: hill-flv, hill_flv: {max_isometric_force: 435.56, optimal_fiber_length: 0.1321, tendon_slack_length: 0.1772, pennation_deg: 0}}
    brachialis: {law: hill-flv, hill_flv: {max_isometric_force: 987.26, optimal_fiber_length: 0.0858, tendon_slack_length: 0.0496, pennation_deg: 0}}
    triceps: {law: hill-flv, hill_flv: {max_isometric_force: 2047.12, optimal_fiber_length: 0.1138, tendon_slack_length: 0.0844, pennation_deg: 9.0}}
    anconeus: {law: hill-flv, hill_flv: {max_isometric_force: 262.9, optimal_fiber_length: 0.0259, tendon_slack_length: 0.0288, pennation_deg: 0}}
    brachioradialis: {law: hill-flv, hill_flv: {max_isometric_force: 272.5, optimal_fiber_length: 0.1020, tendon_slack_length: 0.1866, pennation_deg: 0}}
    supinator: {law: hill-flv, hill_flv: {max_isometric_force: 339.1, optimal_fiber_length: 0.030, tendon_slack_length: 0.0160, pennation_deg: 0}}
    pronator_teres: {law: hill-flv, hill_flv: {max_isometric_force: 557.2, optimal_fiber_length: 0.0492, tendon_slack_length: 0.0813, pennation_deg: 10.0}}
    pronator_quadratus: {law: hill-flv, hill_flv: {max_isometric_force: 284.7, optimal_fiber_length: 0.0282, tendon_slack_length: 0.0149, pennation_deg: 10.0}}
