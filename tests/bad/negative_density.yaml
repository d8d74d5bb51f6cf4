# expect: 3 negative_density.yaml:5:21: model.bodies.ulna.density: expected a number in (0, 30000] kg/m^3, got -5 (out of range)
include: ../scenes/bare_model.yaml
model:
  bodies:
    ulna: {density: -5}
