model: null
experiment: ~
