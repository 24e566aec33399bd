extends: base.yaml
events:
  - {t: 0.055 s, set: {vehicle.max_accel: 3}}
