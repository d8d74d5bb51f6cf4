# expect: 4 unsupported.xyz
include: ../scenes/bare_model.yaml
model:
  bodies:
    probe: {mesh: ../meshes/unsupported.xyz, density: 1100}
