# expect: 3 unknown_key.yaml:4:3: experiment.durration: unknown key 'durration' (did you mean 'duration'?)
include: ../scenes/bare_model.yaml
experiment:
  durration: 2
