base: base.yaml
combine: zip
parameters:
  - {key: a.b, values: [1, 2]}
  - {key: a.c, values: [1]}
