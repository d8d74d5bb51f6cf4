# expect: 3 zero_timestep.yaml:4:13: experiment.timestep: expected a number in [1e-06, 0.01] s, got 0 (out of range)
include: ../scenes/bare_model.yaml
experiment:
  timestep: 0
