# expect: 3 syntax.yaml:6:1: YAML syntax error: flow sequence without a closing bracket
include: ../scenes/bare_model.yaml
experiment:
  gravity: [0, -9.81, 0
  duration: 2
