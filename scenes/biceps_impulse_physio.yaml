# The paper's biceps impulse (section VI.A) on a physiological arm under gravity: the real
# forearm and hand (1.6725 kg, scenes/elbow.yaml), the paper's linear-Hill muscles (Kse
# 1000 N/m, Kpe 200 N/m, B 120 N s/m, AnimatLab's stimulus-tension sigmoid: centre -40 mV,
# steepness 150 /V) with each curve's amplitude, upper output and clamp scaled to the
# muscle's maximum isometric force instead of AnimatLab's 1000 N (the forces of
# scenes/elbow_hill.yaml before its strength fit, issue 13 item 6: arm26, MyoArm, Holzbaur;
# kept here, this scene's behaviour is tuned to them). Elbow damping 0.5 N m s/rad, the value of
# MyoSuite's MyoElbow model (MyoHub/myo_sim, elbow/assets/myoelbow_2dof6muscles_body.xml,
# r_elbow_flex damping="0.5"): without it the forearm rings (about 1.1 Hz, still 0.6 deg peak to peak
# 2-5 s into the impulse, about the held angle), because only the muscles carrying tension damp it. Pronation is
# locked at neutral: the paper's passive pronators and supinators (Kpe 200 N/m) cannot hold
# the forearm's roll under gravity (it rolls onto the -85 deg stop).
#
# Posture. At 90 deg the forearm's weight pulls 2.9 N m about the elbow. A postural current of
# 47.78 nA on the brachialis neuron holds it (found by bisection: the current at which the
# flexion lock's moment vanishes at 90 deg): V = -52.27 mV, the brachialis at 93 N on its
# 3.13 cm moment arm. The brachioradialis gets none: it supinates the forearm. Nor do the
# biceps: on the sigmoid's tail 27 nA multiplies the active force by exp(0.150 x 27) = 57, so
# a biceps already carrying posture would be driven towards its maximum.
#
# The brachialis' rest length. The posture is force-controlled (the current sets the force,
# not a length), so it is stable only if the flexion moment falls as the forearm rises. With
# the length-tension curve's rest length at the 90 deg path length (the default), the
# brachialis sits at the curve's peak, where shortening costs no force to first order, while
# its moment arm round the humeral wrap grows with flexion (3.13 cm at 90 deg, 3.18 at 101):
# linearised above 90 deg, +0.24 N m/rad from the growing arm against -0.16 from its Kpe and
# -0.06 from the triceps' Kpe (the shortened biceps are clamped at 0 N), a net +0.02 that does
# not restore; the weight's moment only falls on either side of horizontal. Any push upwards
# then carried the forearm on to a second equilibrium at 101.2 deg, where the curve's
# quadratic fall finally balances. The brachialis' rest length here is therefore its
# optimal length, optimal fibre length + tendon slack length of an earlier Hill fit in
# scenes/elbow_hill.yaml (0.0858 + 0.0496 = 0.1354 m; pennation 0): at 90 deg its path is
# 0.1196 m, 1.6 cm short of it, on the ascending limb, and shortening loses force (about
# -2.1 N m/rad; l_width stays 0.3 x rest length = 4.06 cm). The other muscles keep the rest length of the 90 deg pose, the paper's zero
# passive tension at rest: the paper's Kpe acts on L - L_rest unclipped, so at their optimal
# lengths the biceps would push with -3.8 N and -5.0 N of "passive" force, cancelling the
# few newtons 27 nA gives them (measured: a 0.4 deg rise).
#
# The run starts settled (experiment.initial.settled): every neuron at the steady potential of
# its t = 0 current, every muscle at its isometric tension, so the posture holds from t = 0.
#
# Then 27 nA on both biceps neurons from 1 s to 6 s (the paper's 5 s impulse); 24 s.
# It rises 6.1 deg without ringing, holds, and returns to 90.02 deg (within 1 deg by 6.8 s);
# tests/test_paper.c checks that, and that a 0.3 s kick dies out (the posture is stable).
include: elbow.yaml
model:
  elbow: {flexion_damping: 0.5}
  muscles:
    biceps_radius: {linear_hill: {max_tension: 624.3, stimulus_tension: {amplitude: 624.3, upper_output: 624.3}}}
    biceps_ulna: {linear_hill: {max_tension: 435.56, stimulus_tension: {amplitude: 435.56, upper_output: 435.56}}}
    brachialis: {linear_hill: {max_tension: 987.26, rest_length: 0.1354, stimulus_tension: {amplitude: 987.26, upper_output: 987.26}}}
    triceps: {linear_hill: {max_tension: 2047.12, stimulus_tension: {amplitude: 2047.12, upper_output: 2047.12}}}
    anconeus: {linear_hill: {max_tension: 262.9, stimulus_tension: {amplitude: 262.9, upper_output: 262.9}}}
    brachioradialis: {linear_hill: {max_tension: 272.5, stimulus_tension: {amplitude: 272.5, upper_output: 272.5}}}
    supinator: {linear_hill: {max_tension: 339.1, stimulus_tension: {amplitude: 339.1, upper_output: 339.1}}}
    pronator_teres: {linear_hill: {max_tension: 557.2, stimulus_tension: {amplitude: 557.2, upper_output: 557.2}}}
    pronator_quadratus: {linear_hill: {max_tension: 284.7, stimulus_tension: {amplitude: 284.7, upper_output: 284.7}}}
experiment:
  duration: 24
  timestep: 0.001
  gravity: [0, -9.81, 0]
  initial: {flexion_deg: 90, pronation_deg: 0, settled: true}
  lock: {pronation_deg: 0}
  stimuli:
    brachialis_posture: {neuron: brachialis_mn, amplitude_nA: 47.78, start: 0}
    biceps_radius_27nA: {neuron: biceps_radius_mn, amplitude_nA: 27, start: 1, end: 6}
    biceps_ulna_27nA: {neuron: biceps_ulna_mn, amplitude_nA: 27, start: 1, end: 6}
output:
  record_every: 10
