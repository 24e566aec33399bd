name: case3_speed
base: base.yaml
set: [run.record_wall_time=false]
combine: grid
parameters:
  - key: guidance.cruise_speed
    values: [5 ft/s, 10 ft/s]
  - key: vehicle.max_speed_horizontal
    range: {start: 2 m/s, stop: 6 m/s, step: 1 m/s}
  - key: mission.arrival_tolerance
    unit: ft
    range: {start: 1, stop: 10, count: 4}
samples:
  count: 20
  seed: 7
  parameters:
    - {key: run.seed, integer: [1, 1000000]}
    - {key: vehicle.tau.0, uniform: [0.2 s, 0.4 s]}
    - {key: guidance.max_accel, normal: [0.5 m/s^2, 0.05 m/s^2]}
    - {key: vehicle.model, choice: [point_mass, rmax]}
