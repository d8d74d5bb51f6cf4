# A muscle whose path crosses a cylinder fixed on the humerus, with both ends on the
# humerus too: a fixed geometry to compare with the hand-computed geodesic. And a muscle
# with a conditional via point.
include: bare_model.yaml
model:
  muscles:
    over_cylinder:
      path:
        - {body: humerus, point: [0.0, 0.10, 0.30]}     # P: y = +d in the cylinder frame
        - {body: humerus, point: [0.0, -0.10, 0.34]}    # Q: y = -d, 0.04 m further along z
      wrap:
        - {body: humerus, center: [0.0, 0.0, 0.30], axis: [0, 0, 1], radius: 0.03,
           after_point: 0, side: -1}
    with_conditional:
      path:
        - {body: humerus, point: [0.02, 0.12, 0.0]}
        - {body: humerus, point: [0.04, 0.0, 0.0], conditional: {coordinate: flexion, range_deg: [60, 180]}}
        - {body: ulna, point: [0.01, -0.05, -0.01]}
