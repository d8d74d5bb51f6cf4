# flattened from tests/bad/not_a_list.yaml (original expect: 3 not_a_list.yaml:4:12: experiment.gravity: expected a list of 3 numbers in m/s^2, e.g. [0, 0, 0], got a scalar)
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
  gravity: 9.81
