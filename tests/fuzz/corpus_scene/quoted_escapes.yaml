# a single-quoted scalar with many escapes (libfyaml 0.7.12 leaks its chunk array here)
model:
  elbow: {humeroulnar: ''''''''''''''''''''''''''''''''''''''''}
  bodies: {humerus: {mass: '2'''}}
