# flattened from tests/scenes/bare_model.yaml
model:
  bodies:
    humerus:
      mass: 2.0325
      com: [0, 0.116, -0.005]
      inertia: [0.011946, 0.004121, 0.013409, 0, 0, 0]
    ulna:
      mass: 0.6075
      com: [0, -0.114, -0.007]
      inertia: [0.002962, 0.000618, 0.003213, 0, 0, 0]
    radius:
      mass: 0.6075
      com: [0, -0.133, 0.02]
      inertia: [0.002962, 0.000618, 0.003213, 0, 0, 0]
    hand:
      mass: 0.4575
      com: [0, -0.323, 0.008]
      inertia: [0.000892, 0.000547, 0.00134, 0, 0, 0]
      weld_to: radius
  elbow:
    humerus: humerus
    ulna: ulna
    radius: radius
    trochlea: [0, 0, -0.01]
    capitulum: [0, 0, 0.012]
    druj: [0, -0.228, -0.004]
    mesh_pronation_deg: -90
experiment:
  duration: 2
  initial: {flexion_deg: 90, pronation_deg: 0}
  loads:
    l0: {body: hand, point: [0, -0.3, 0], force: [0, 0, 0]}
    l1: {body: hand, point: [0, -0.3, 0], force: [0, 1, 0]}
    l2: {body: hand, point: [0, -0.3, 0], force: [0, 2, 0]}
    l3: {body: hand, point: [0, -0.3, 0], force: [0, 3, 0]}
    l4: {body: hand, point: [0, -0.3, 0], force: [0, 4, 0]}
    l5: {body: hand, point: [0, -0.3, 0], force: [0, 5, 0]}
    l6: {body: hand, point: [0, -0.3, 0], force: [0, 6, 0]}
    l7: {body: hand, point: [0, -0.3, 0], force: [0, 7, 0]}
    l8: {body: hand, point: [0, -0.3, 0], force: [0, 8, 0]}
    l9: {body: hand, point: [0, -0.3, 0], force: [0, 9, 0]}
    l10: {body: hand, point: [0, -0.3, 0], force: [0, 10, 0]}
    l11: {body: hand, point: [0, -0.3, 0], force: [0, 11, 0]}
    l12: {body: hand, point: [0, -0.3, 0], force: [0, 12, 0]}
    l13: {body: hand, point: [0, -0.3, 0], force: [0, 13, 0]}
    l14: {body: hand, point: [0, -0.3, 0], force: [0, 14, 0]}
    l15: {body: hand, point: [0, -0.3, 0], force: [0, 15, 0]}
    l16: {body: hand, point: [0, -0.3, 0], force: [0, 16, 0]}
    l17: {body: hand, point: [0, -0.3, 0], force: [0, 17, 0]}
    l18: {body: hand, point: [0, -0.3, 0], force: [0, 18, 0]}
    l19: {body: hand, point: [0, -0.3, 0], force: [0, 19, 0]}
    l20: {body: hand, point: [0, -0.3, 0], force: [0, 20, 0]}
    l21: {body: hand, point: [0, -0.3, 0], force: [0, 21, 0]}
    l22: {body: hand, point: [0, -0.3, 0], force: [0, 22, 0]}
    l23: {body: hand, point: [0, -0.3, 0], force: [0, 23, 0]}
    l24: {body: hand, point: [0, -0.3, 0], force: [0, 24, 0]}
    l25: {body: hand, point: [0, -0.3, 0], force: [0, 25, 0]}
    l26: {body: hand, point: [0, -0.3, 0], force: [0, 26, 0]}
    l27: {body: hand, point: [0, -0.3, 0], force: [0, 27, 0]}
    l28: {body: hand, point: [0, -0.3, 0], force: [0, 28, 0]}
    l29: {body: hand, point: [0, -0.3, 0], force: [0, 29, 0]}
    l30: {body: hand, point: [0, -0.3, 0], force: [0, 30, 0]}
    l31: {body: hand, point: [0, -0.3, 0], force: [0, 31, 0]}
    l32: {body: hand, point: [0, -0.3, 0], force: [0, 32, 0]}
