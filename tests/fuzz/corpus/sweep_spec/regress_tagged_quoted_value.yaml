base: base.yaml
parameters:
  - key: 1
    values: [1, 1, m, 2012, .nan, 0]
  - key: 0
    values: [1, 1, !<!#> "'RMAX model, detector ofb_limit.enabled=true` to `set`. Each run takes", 2, 11, mesh]
