# expect: 4 body 'probe' (mesh bad/../meshes/tetra_open.obj): not a closed solid, so its mass would be wrong: mesh is not a valid closed solid (4 vertices, 3 triangles): open: 3 boundary edge(s)
include: ../scenes/bare_model.yaml
model:
  bodies:
    probe: {mesh: ../meshes/tetra_open.obj, density: 1100}
