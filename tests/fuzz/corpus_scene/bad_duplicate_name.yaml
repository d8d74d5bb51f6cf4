# flattened from tests/scenes/bare_model.yaml
model:
  bodies:
    humerus:
      mass: 2.0325
      com: [0, 0.116, -0.005]
    ulna: {mass: 0.6}
    ulna: {mass: 0.7}
