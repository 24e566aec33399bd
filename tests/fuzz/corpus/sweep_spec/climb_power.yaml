# Available power on the climb-limit study (thesis §4.2, Fig. 42: 6,300 of 11,500 lbf ft/s),
# RMAX model, detector off: scenes/studies/climb_limit.yaml (0.828 of rated power there, the
# fraction at which this model's vertical climb saturates at 18 ft/s; docs/vehicle.md).
# Detector on: add `guidance.intoptoa.climb_limit.enabled=true` to `set`. Each run takes
# ~30 s of wall time (INTOPTOA solves).
name: climb_power
base: base.yaml
set: [vehicle.model=rmax, run.record_wall_time=false]
parameters:
  - key: vehicle.engine.available_power_fraction
    values: [0.70, 0.75, 0.80, 0.828, 0.90, 1.00]
