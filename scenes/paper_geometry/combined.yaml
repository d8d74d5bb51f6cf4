# Paper section VII, "a combined movement of bending with pronation", on the paper's
# geometry (arm.yaml): both biceps (27 nA) and the pronator teres (32 nA) for 5 s, elbow
# free; 10 s. Gravity off.
include: arm.yaml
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
  name: paper_geometry_combined
  record_every: 10
