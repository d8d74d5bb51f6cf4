# expect: 3 duplicate_name.yaml:6:5: duplicate key 'ulna' (first given at line 5, column 5)
include: ../scenes/bare_model.yaml
model:
  bodies:
    ulna: {mass: 0.6}
    ulna: {mass: 0.7}
