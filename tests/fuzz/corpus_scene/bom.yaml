model:
  bodies: {}
