# expect: 3 table_times.yaml:6:81: experiment.loads.w.table[1]: table times must increase strictly
include: ../scenes/bare_model.yaml
experiment:
  loads:
    w:
      {body: hand, point: [0, -0.33, 0], profile: table, table: [[0, 0, -1, 0], [0, 0, -2, 0]]}
