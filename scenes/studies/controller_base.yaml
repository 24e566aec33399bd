# Adaptive-controller studies (issue 4, docs/controller.md): the common part. On its own it is a
# 60 s hover hold at 30 m with the RMAX model under the adaptive controller.
name: controller_hover_hold
description: RMAX-class model under the NN adaptive controller with PCH, hover hold at 30 m.
scene:
  ground: {height: 0 m}
vehicle:
  model: rmax
  controller:
    yaw_oscillation: {enabled: false}
guidance: {plugin: builtin:waypoints, cruise_speed: 5 m/s, max_accel: 10 ft/s^2}
mission: {start: [0 m, 0 m, 30 m], waypoints: [[0 m, 0 m, 30 m]], arrival_tolerance: 1 m}
run:
  duration: 60 s
  base_step: 0.01 s
  seed: 1
  stop_on_arrival: false
  rates: {guidance: 10 Hz, control: 100 Hz, log: 10 Hz}
