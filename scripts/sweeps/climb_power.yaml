# Available power on the climb-limit study (thesis §6.4, Fig. 42), RMAX model.
# WAITING for keys: vehicle.model=rmax wired into the kernel with its engine section
# (vehicle.engine.available_power_fraction) and the study scene; case 3 (the wall) stands in
# as the base until scenes/studies/ has it.
name: climb_power
base: ../../scenes/benchmark/case3.yaml
set: [vehicle.model=rmax]
parameters:
  - key: vehicle.engine.available_power_fraction
    values: [0.70, 0.75, 0.80, 0.828, 0.90, 1.00]
