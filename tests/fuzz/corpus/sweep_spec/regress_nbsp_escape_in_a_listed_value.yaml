base: base.yaml
parameters:
  - key: a
    values: [1, "\_x"]
