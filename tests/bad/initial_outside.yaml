# expect: 3 experiment.initial.flexion_deg: 170 deg is outside the flexion limits [0, 145] deg
include: ../scenes/bare_model.yaml
experiment:
  initial: {flexion_deg: 170}
