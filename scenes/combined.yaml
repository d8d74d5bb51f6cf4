# Paper section VII: "a combined movement of bending with pronation". Both biceps neurons
# (27 nA) and the pronator teres neuron (32 nA) are driven together for 5 s, elbow free.
# Gravity off, as in the paper's other experiments.
include: elbow.yaml
experiment:
  duration: 10
  timestep: 0.001
  gravity: [0, 0, 0]
  initial: {flexion_deg: 90, pronation_deg: 0}
  stimuli:
    biceps_radius_27nA: {neuron: biceps_radius_mn, amplitude_nA: 27, start: 0, end: 5}
    biceps_ulna_27nA: {neuron: biceps_ulna_mn, amplitude_nA: 27, start: 0, end: 5}
    pronator_teres_32nA: {neuron: pronator_teres_mn, amplitude_nA: 32, start: 0, end: 5}
output:
  record_every: 10
