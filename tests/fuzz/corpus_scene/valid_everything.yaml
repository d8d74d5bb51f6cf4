model:
  bodies:
    humerus:
      mass: 2.0325
      com: [0, 0.116, -0.005]
      inertia: [0.011946, 0.004121, 0.013409, 0, 0, 0]
    ulna:
      mass: 0.6075
      com: [0, -0.114, -0.007]
      inertia: [0.002962, 0.000618, 0.003213, 0, 0, 0]
    radius:
      mass: 0.6075
      com: [0, -0.133, 0.02]
      inertia: [0.002962, 0.000618, 0.003213, 0, 0, 0]
    hand:
      mass: 0.4575
      com: [0, -0.323, 0.008]
      inertia: [0.000892, 0.000547, 0.00134, 0, 0, 0]
      weld_to: radius
  elbow:
    humerus: humerus
    ulna: ulna
    radius: radius
    trochlea: [0, 0, -0.01]
    capitulum: [0, 0, 0.012]
    druj: [0, -0.228, -0.004]
    mesh_pronation_deg: -90
  neurons:
    flexor_mn: {rest_potential_mV: -100, time_constant_ms: 100, relative_size: 1.5}
  muscle_defaults:
    law: hill-flv
    hill_flv: {max_isometric_force: 600, optimal_fiber_length: 0.12, tendon_slack_length: 0.2,
               pennation_deg: 5, max_contraction_velocity: 10, activation_time_constant: 0.01,
               deactivation_time_constant: 0.04, min_activation: 0.01}
    color: [0.8, 0.2, 0.2]
  muscles:
    flexor:
      neuron: flexor_mn
      excitation_from_neuron_mV: [-100, -60]
      path:
        - {body: humerus, point: [0.017, 0.115, 0.006]}
        - {body: humerus, point: [0.03, 0.0, 0.0], conditional: {coordinate: flexion, range_deg: [0, 90]}}
        - {body: radius, point: [0.006, -0.040, 0.008]}
      wrap:
        - {body: humerus, center: [0, 0, 0], axis: [0, 0, 1], radius: 0.015, after_point: 1, side: -1}
    extensor:
      law: linear-hill
      linear_hill:
        kse: 1000
        kpe: 200
        damping: 120
        max_tension: 100
        rest_length: 0
        l_width: 0
        stimulus_tension: {x_offset_mV: -40, amplitude: 1000, steepness_per_V: 150, y_offset: 0,
                           use_limits: yes, lower_limit_mV: -100, lower_output: 0, upper_limit_mV: 0, upper_output: 1000}
      path:
        - {body: humerus, point: [-0.02, 0.15, 0.0]}
        - {body: ulna, point: [-0.02, 0.01, -0.008]}
    tonic:
      excitation: 0.2
      path:
        - {body: humerus, point: [0.01, 0.2, 0.01]}
        - {body: ulna, point: [0.01, -0.05, -0.01]}
experiment:
  duration: 1.5
  timestep: 0.0005
  gravity: [0, -9.81, 0]
  initial: {flexion_deg: 45, pronation_deg: 10, flexion_velocity_deg_s: 5, pronation_velocity_deg_s: -5}
  lock: {pronation_deg: 10}
  solver: {erp: 0.2, cfm: 1e-9}
  loads:
    weight: {body: hand, point: [0, -0.32, 0], weight_kg: 2}
    push: {body: radius, point: [0.01, -0.2, 0.01], force: [5, 0, 0], profile: step, start: 0.5, end: 1.0}
    ramped: {body: ulna, point: [0, -0.1, 0], force: [0, 0, 3], profile: ramp, ramp_time: 0.3}
    tabled:
      body: radius
      point: [0, -0.1, 0.02]
      profile: table
      table: [[0, 0, 0, 0], [0.5, 1, 2, 3], [1.0, 0, 0, 0]]
  stimuli:
    on: {neuron: flexor_mn, amplitude_nA: 20, start: 0.1, end: 0.9}
    ramp: {neuron: flexor_mn, amplitude_nA: 5, profile: ramp, ramp_time: 0.2}
    tab: {neuron: flexor_mn, profile: table, table: [[0, 0], [0.5, 10], [1, 0]]}
output:
  root: out
  name: fuzz-run.1
  record_every: 5
render:
  enabled: true
  width: 320
  height: 240
  fps: 30
  view: custom
  camera: {eye: [1, 0.5, 1], target: [0, -0.1, 0], up: [0, 1, 0]}
  fov_deg: 40
  distance: 0
  background: [0.1, 0.1, 0.1]
  draw: {muscles: true, loads: on, axes: off, grid: false, overlay: no}
  muscle_width_by_force: true
  video: false
sweep:
  key: experiment.initial.flexion_deg
  values: [30, 60, 90]
