model:
  ? [a, b]
  : c
  ? {x: 1}
  : d
