# expect: 3 coincident_points.yaml:8:11: model.muscles.m.path[1].point: this path point coincides with the previous one
include: ../scenes/bare_model.yaml
model:
  muscles:
    m:
      path:
        - {body: humerus, point: [0.01, 0.1, 0.0]}
        - {body: ulna, point: [0.01, 0.1, 0.0]}
