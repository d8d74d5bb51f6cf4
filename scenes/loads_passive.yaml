# The load sweep of loads.yaml without muscle activation: every muscle relaxed, the weights
# pull the forearm down until the passive muscles and the extension stop hold it.
include: loads.yaml
experiment:
  stimuli: null
