# expect: 3 limits_reversed.yaml:5:25: model.elbow.flexion_limits_deg: the lower limit must be below the upper limit
include: ../scenes/bare_model.yaml
model:
  elbow:
    flexion_limits_deg: [145, 0]
