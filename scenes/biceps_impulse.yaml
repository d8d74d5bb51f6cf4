# Paper section VI.A, Figs. 16-18: "impulse over the biceps brachii".
# Both biceps neurons (the two actuators, radial and ulnar insertions) receive a constant
# 27 nA from t = 0 to 5 s. The arm starts at 90 deg flexion (humerus vertical, forearm
# horizontal) and is released; the run goes on to 12 s to show the return to rest.
#
# Gravity is off. The paper's arm returns to 90 deg after the impulse with every muscle at
# zero tension, which can only happen if the forearm's weight is negligible against its
# 6 N muscles (an AnimatLab density read as g/cm^3 with gram mass units would make the
# forearm 1.5 g). This scene reproduces that regime; biceps_impulse_gravity.yaml runs the
# same stimulus on a 1.67 kg forearm under gravity.
include: elbow.yaml
experiment:
  duration: 12
  timestep: 0.001
  gravity: [0, 0, 0]
  initial: {flexion_deg: 90, pronation_deg: 0}
  stimuli:
    biceps_radius_27nA: {neuron: biceps_radius_mn, amplitude_nA: 27, start: 0, end: 5}
    biceps_ulna_27nA: {neuron: biceps_ulna_mn, amplitude_nA: 27, start: 0, end: 5}
output:
  record_every: 10
