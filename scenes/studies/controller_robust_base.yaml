# Robustness studies: a course that excites every axis (out 60 m, climb 10 m sideways, back) at
# 5 m/s. Each controller_robust_*.yaml changes the flown vehicle (the controller stays designed
# on the nominal parameters, design_params: nominal). Run each twice, network on and off:
#   ofnsim run controller_robust_mass_plus20.yaml --out A
#   ofnsim run controller_robust_mass_plus20.yaml --set vehicle.controller.nn.enabled=false --out B
# and compare ctrl_err_outer_m (vehicle to hedged reference).
extends: controller_base.yaml
name: controller_robust_nominal
description: Robustness course, nominal vehicle.
mission:
  start: [0 m, 0 m, 30 m]
  waypoints: [[60 m, 0 m, 30 m], [60 m, 30 m, 40 m], [0 m, 30 m, 40 m], [0 m, 0 m, 30 m]]
run: {duration: 90 s, stop_on_arrival: true}
