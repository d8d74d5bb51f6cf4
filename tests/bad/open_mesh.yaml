# expect: 4 body 'probe' (mesh bad/../meshes/tetra_open.obj, 3 triangles): not a closed solid, so its mass from density x volume would be wrong: open: 3 boundary edge(s)
include: ../scenes/bare_model.yaml
model:
  bodies:
    probe: {mesh: ../meshes/tetra_open.obj, density: 1100}
