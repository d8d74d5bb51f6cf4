# expect: 4 missing_mesh.yaml:5:18: model.bodies.ulna.mesh: mesh file 'no_such_ulna.obj' not found
include: ../scenes/bare_model.yaml
model:
  bodies:
    ulna: {mesh: no_such_ulna.obj}
