# expect: 3 enum_typo.yaml:5:18: model.elbow.humeroulnar: expected one of ball_amotor, hinge, got "hinje" (did you mean 'hinge'?)
include: ../scenes/bare_model.yaml
model:
  elbow:
    humeroulnar: hinje
