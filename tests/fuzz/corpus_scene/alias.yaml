model:
  bodies:
    humerus: &h {mass: 2, com: [0, 0.1, 0], inertia: [0.01, 0.004, 0.013, 0, 0, 0]}
    ulna: *h
