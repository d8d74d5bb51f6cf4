# expect: 4 garbage.stl
include: ../scenes/bare_model.yaml
model:
  bodies:
    probe: {mesh: ../meshes/garbage.stl, density: 1100}
