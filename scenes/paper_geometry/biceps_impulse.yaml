# Paper section VI.A, Figs. 16-18, on the paper's geometry (arm.yaml): 27 nA on both biceps
# neurons from t = 0 to 5 s, from 90 deg flexion, released; 12 s. Gravity off, as in
# ../biceps_impulse.yaml (the paper's zero tensions at rest at 90 deg cannot hold a real
# forearm's weight; see the README).
include: arm.yaml
experiment:
  duration: 12
  timestep: 0.001
  gravity: [0, 0, 0]
  initial: {flexion_deg: 90, pronation_deg: 0}
  stimuli:
    biceps_radius_27nA: {neuron: biceps_radius_mn, amplitude_nA: 27, start: 0, end: 5}
    biceps_ulna_27nA: {neuron: biceps_ulna_mn, amplitude_nA: 27, start: 0, end: 5}
output:
  name: paper_geometry_biceps_impulse
  record_every: 10
