# expect: 3 wrong_type.yaml:4:13: experiment.duration: expected a number in (0, 1e+06] s, got "ten seconds"
include: ../scenes/bare_model.yaml
experiment:
  duration: ten seconds
