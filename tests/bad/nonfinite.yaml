# expect: 3 nonfinite.yaml:4:13: experiment.timestep: expected a number in [1e-06, 0.01] s, got the non-finite value ".nan"
include: ../scenes/bare_model.yaml
experiment:
  timestep: .nan
