# Paper section VI.B, Figs. 19-20, on the paper's geometry (arm.yaml): the humeroulnar joint
# locked at 90 deg, 32 nA on the pronator teres neuron for 5 s; 8 s. Gravity off.
include: arm.yaml
experiment:
  duration: 8
  timestep: 0.001
  gravity: [0, 0, 0]
  initial: {flexion_deg: 90, pronation_deg: 0}
  lock: {flexion_deg: 90}
  stimuli:
    pronator_teres_32nA: {neuron: pronator_teres_mn, amplitude_nA: 32, start: 0, end: 5}
output:
  name: paper_geometry_pronation
  record_every: 10
