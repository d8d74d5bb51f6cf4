# The paper's biceps impulse (biceps_impulse.yaml) under gravity, with the real segment
# masses (forearm + hand 1.6725 kg). The paper's muscles (Kse 1000 N/m, Kpe 200 N/m, B 120
# N s/m, the AnimatLab stimulus-tension curve: about 6 N each at 27 nA) cannot hold the
# forearm up: it falls towards extension, stretching the flexors until their passive
# tension and the stops hold it.
include: biceps_impulse.yaml
experiment:
  gravity: [0, -9.81, 0]
