# expect: 3 stimulus_backwards.yaml:4:69: experiment.stimuli.s.end: the stimulus ends before it starts
include: neurons_base.yaml
experiment:
  stimuli: {s: {neuron: biceps_mn, amplitude_nA: 27, start: 5, end: 2}}
