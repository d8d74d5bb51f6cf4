# expect: 0 (a base file for the neuron cases; valid on its own)
include: ../scenes/bare_model.yaml
model:
  neurons:
    biceps_mn: {rest_potential_mV: -100, time_constant_ms: 100}
  muscles:
    biceps:
      neuron: biceps_mn
      path:
        - {body: humerus, point: [0.017, 0.115, 0.006]}
        - {body: radius, point: [0.006, -0.040, 0.008]}
