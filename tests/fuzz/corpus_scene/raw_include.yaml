# expect: 3 circular include
include: circular_b.yaml
