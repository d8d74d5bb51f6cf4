# expect: 3 not_a_list.yaml:4:12: experiment.gravity: expected a list of 3 numbers in m/s^2, e.g. [0, 0, 0], got a scalar
include: ../scenes/bare_model.yaml
experiment:
  gravity: 9.81
