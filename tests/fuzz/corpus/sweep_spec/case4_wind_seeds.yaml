# Turbulence intensity on benchmark case 4 (the cube), Monte Carlo over seeds: 4 intensities x
# 10 seeded samples of run.seed (the same 10 seeds at every intensity: common random numbers).
# The keys are accepted now. With the default waypoint follower the vehicle flies into the cube;
# add guidance.plugin=builtin:intoptoa to `set` for avoidance.
name: case4_wind_seeds
base: base.yaml
set: [vehicle.model=rmax, vehicle.wind.turbulence.enabled=true]
parameters:
  - key: vehicle.wind.turbulence.wind_speed_20ft
    values: [0 kn, 15 kn, 30 kn, 45 kn]
samples:
  count: 10
  seed: 2012
  parameters:
    - {key: run.seed, integer: [1, 1000000]}
