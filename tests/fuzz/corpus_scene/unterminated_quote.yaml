model:
  bodies:
    humerus: {mass: "2
