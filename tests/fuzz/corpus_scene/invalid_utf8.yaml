model:
  bodies:
    ÿþ: {mass: 1}
