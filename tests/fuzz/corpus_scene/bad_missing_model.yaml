# flattened from tests/bad/missing_model.yaml (original expect: 3 missing_model.yaml:2:1: model: missing required key)
experiment: {duration: 1}
