# expect: 4 inverted
include: ../scenes/bare_model.yaml
model:
  bodies:
    probe: {mesh: ../meshes/tetra_inverted.obj, density: 1100}
