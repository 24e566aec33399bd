base: base.yaml
parameters:
  - key: a.b
    values: [{"k\x00y": 1}]
