# expect: 5 trochlea and capitulum are 0 mm apart
include: ../scenes/bare_model.yaml
model:
  elbow:
    capitulum: [0, 0, -0.010]
