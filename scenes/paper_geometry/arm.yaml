# The paper's geometry (section VI): the arm of scenes/elbow.yaml (bodies, joints, neurons,
# the paper's linear-Hill muscles) with the biceps and triceps attached as in AnimatLab's
# symmetric tutorial limb (the arm of its "Limb Stiffness" example, whose Kse/Kpe/B the
# paper uses): straight lines from the humerus to levers on the forearm at equal distances
# on either side of the elbow, so that biceps and triceps have the same moment arm,
# 2.3 cm at 90 deg flexion.
#
# Why: the paper's own pairs of numbers (biceps about 2 cm shorter while the forearm rises
# to about 50 deg above the horizontal, the triceps about as much longer) imply moment arms
# of about 2 cm / (50 deg in rad) = 2.3 cm, equal for flexor and extensor. The anatomical
# paths of scenes/elbow.yaml give the biceps 3.8 cm and the triceps 1.9 cm at 90 deg.
#
# Geometry (reference frame: x anterior, y superior, z lateral; origin on the flexion axis):
#   biceps origins 0.25 m up the humerus, 2 cm in front of its axis; triceps 2 cm behind it.
#   biceps_radius inserts on the radius ON the pronation axis (capitulum -> ulnar head),
#   2.3 cm distal of the capitulum, so pronation does not change its length; biceps_ulna on
#   the ulna 2.3 cm distal of the flexion axis; triceps on the ulna 2.3 cm proximal of the
#   flexion axis (the tutorial's lever "on the other side of the elbow", an olecranon).
#   Moment arm of a straight line from (a, D) to a lever of length d at flexion q:
#   d (D sin q -+ a cos q) / |P - Q|, 2.3 cm for both at 90 deg (elbowsim moment-arms).
# The six other muscles keep the anatomical paths of scenes/elbow.yaml as of this file
# (copied, so that path changes there do not move the paper's experiments).
include: ../elbow.yaml
model:
  muscles:
    biceps_radius:
      path:
        - {body: humerus, point: [0.020, 0.250, 0.010]}
        - {body: radius, point: [0.0, -0.02294, 0.01039]}
      wrap: []
    biceps_ulna:
      path:
        - {body: humerus, point: [0.020, 0.250, -0.006]}
        - {body: ulna, point: [0.0, -0.023, -0.006]}
      wrap: []
    triceps:
      path:
        - {body: humerus, point: [-0.020, 0.250, 0.0]}
        - {body: ulna, point: [0.0, 0.023, 0.0]}
      wrap: []
    brachialis:
      path:
        - {body: humerus, point: [0.004, 0.117, 0.005]}
        - {body: humerus, point: [0.013, 0.040, 0.000]}
        - {body: ulna, point: [0.008, -0.026, -0.008]}
      wrap: []
    anconeus:
      path:
        - {body: humerus, point: [-0.016, 0.022, 0.022]}
        - {body: ulna, point: [-0.020, -0.028, -0.002]}
      wrap:
        - {body: humerus, center: [-0.003, -0.0015, 0.0], axis: [0, 0, 1], radius: 0.012,
           after_point: 0, side: 1}
    brachioradialis:
      path:
        - {body: humerus, point: [-0.002, 0.075, 0.022]}
        - {body: radius, point: [0.012, -0.120, 0.030]}
        - {body: radius, point: [0.004, -0.232, 0.030]}
      wrap: []
    supinator:
      path:
        - {body: ulna, point: [-0.016, -0.035, 0.004]}
        - {body: radius, point: [-0.0085, -0.055, 0.0166]}
      wrap:
        - {body: radius, center: [0.0, -0.0456, 0.0088], axis: [0.0, 0.228, 0.016], radius: 0.008,
           after_point: 0, side: 1}
    pronator_teres:
      path:
        - {body: humerus, point: [0.004, 0.010, -0.036]}
        - {body: ulna, point: [0.0085, -0.034, -0.014]}
        - {body: radius, point: [-0.0075, -0.110, 0.025]}
      wrap:
        - {body: radius, center: [0.0, -0.09, 0.0057], axis: [0.0, 0.228, 0.016], radius: 0.009,
           after_point: 1, side: -1}
    pronator_quadratus:
      path:
        - {body: ulna, point: [-0.004, -0.205, -0.0140]}
        - {body: radius, point: [0.010, -0.210, 0.022]}
      wrap:
        - {body: ulna, center: [0.0, -0.208, -0.0026], axis: [0.0, 0.228, 0.016], radius: 0.009,
           after_point: 0, side: -1}
output:
  name: paper_geometry_arm   # the experiments that include this file name their own
