model:
  bodies:
    humerus: {mass: 1e999, com: [0x10, 0o7, 1_000]}
