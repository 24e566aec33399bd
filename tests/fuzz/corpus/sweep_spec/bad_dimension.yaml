base: base.yaml
parameters:
  - {key: vehicle.mass, values: [1 kg, 2 m]}
