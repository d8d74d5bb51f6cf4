# expect: 3 negative_mass.yaml:5:18: model.bodies.ulna.mass: expected a number in (0, 1000] kg, got -0.6 (out of range)
include: ../scenes/bare_model.yaml
model:
  bodies:
    ulna: {mass: -0.6}
