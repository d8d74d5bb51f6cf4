# expect: 3 missing_include.yaml:2:10: include: cannot open
include: no_such_model.yaml
