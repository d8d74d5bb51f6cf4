# expect: 3 model.bodies.ulna.inertia: not a physical inertia tensor
include: ../scenes/bare_model.yaml
model:
  bodies:
    ulna: {inertia: [0.001, 0.001, 0.01, 0, 0, 0]}
