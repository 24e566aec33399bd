# Available power on the climb-limit study (thesis §6.4, Fig. 42), RMAX model.
# The keys are accepted now; case 3 (the wall, which needs a climb) stands in as the base until
# scenes/studies/ has the climb-limit study scene.
name: climb_power
base: ../../scenes/benchmark/case3.yaml
set: [vehicle.model=rmax]
parameters:
  - key: vehicle.engine.available_power_fraction
    values: [0.70, 0.75, 0.80, 0.828, 0.90, 1.00]
