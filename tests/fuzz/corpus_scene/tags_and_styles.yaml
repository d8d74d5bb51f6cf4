%YAML 1.2
%TAG !e! tag:elbowsim,2024:
--- !e!scene
model:
  bodies:
    "humerus": {mass: !!float 2.0, com: ['0', "0.1", 0], inertia: [0.01, 0.004, 0.013, 0, 0, 0]}
    'ulna': {mass: 0.6, com: [0, -0.1, 0], inertia: [0.003, 0.0006, 0.003, 0, 0, 0]}
    ? radius
    : {mass: 0.6, com: [0, -0.13, 0.02], inertia: [0.003, 0.0006, 0.003, 0, 0, 0]}
  elbow: {humerus: humerus, ulna: ulna, radius: radius, trochlea: [0, 0, -0.01], capitulum: [0, 0, 0.012], druj: [0, -0.228, -0.004]}
output:
  name: |
    multi
    line
  root: >-
    folded
    root
