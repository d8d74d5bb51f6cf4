# expect: 4 empty.obj
include: ../scenes/bare_model.yaml
model:
  bodies:
    probe: {mesh: ../meshes/empty.obj, density: 1100}
