# Paper section VI.A, Figs. 16-18: "impulse over the biceps brachii". Both biceps neurons
# (the two actuators with their radial and ulnar insertions) receive a constant 27 nA from
# t = 0 to 5 s. The arm starts at 90 deg flexion (humerus vertical, forearm horizontal) and
# is released; the run continues to 12 s to show the return to rest.
include: elbow.yaml
experiment:
  duration: 12
  timestep: 0.001
  initial: {flexion_deg: 90, pronation_deg: 0}
  stimuli:
    biceps_radius_27nA: {neuron: biceps_radius_mn, amplitude_nA: 27, start: 0, end: 5}
    biceps_ulna_27nA: {neuron: biceps_ulna_mn, amplitude_nA: 27, start: 0, end: 5}
output:
  record_every: 10
