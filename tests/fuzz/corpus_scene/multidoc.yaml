---
model: {}
---
experiment: {}
...
