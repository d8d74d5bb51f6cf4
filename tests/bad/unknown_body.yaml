# expect: 3 unknown_body.yaml:5:13: model.elbow.radius: unknown body 'radiuss' (did you mean 'radius'?)
include: ../scenes/bare_model.yaml
model:
  elbow:
    radius: radiuss
