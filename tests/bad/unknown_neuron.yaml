# expect: 3 unknown_neuron.yaml:4:25: experiment.stimuli.s.neuron: unknown neuron 'bicep_mn' (did you mean 'biceps_mn'?)
include: neurons_base.yaml
experiment:
  stimuli: {s: {neuron: bicep_mn, amplitude_nA: 27}}
