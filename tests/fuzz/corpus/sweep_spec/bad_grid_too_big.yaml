base: base.yaml
parameters:
  - {key: a, range: {start: 0, stop: 1000, step: 1}}
  - {key: b, range: {start: 0, stop: 1000, step: 1}}
