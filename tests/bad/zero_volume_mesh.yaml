# expect: 4 sheet.obj
include: ../scenes/bare_model.yaml
model:
  bodies:
    probe: {mesh: ../meshes/sheet.obj, density: 1100}
