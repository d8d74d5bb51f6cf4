model:
  bodies:
    humerus: {mass: .inf}
    ulna: {mass: -.Inf}
    radius: {mass: nan}
