# Fig. 63-64 (thesis §5.6): level flight with the optimiser's solve latency, asynchronous
# execution (the thesis's multi-threaded optimisation: the command keeps being sampled from the
# last solution while a solve runs, and the new solution is used when it finishes).
# ofnsim models the latency in guidance steps (guidance.intoptoa.latency_steps: a solve started at
# step k is active from step k + latency_steps; docs/intoptoa.md). At 10 Hz guidance: 0 steps
# (instant), 1 (0.1 s), 5 (0.5 s) and 10 (1 s, the thesis's "up to a second"); variants
# latency_level_0s1.yaml, latency_level_0s5.yaml and latency_level_1s.yaml.
# Fig. 63, blocking (single-threaded: the command is frozen while a solve is pending):
# latency_level_blocking_{0s1,0s5,1s}.yaml (guidance.intoptoa.execution: blocking).
# Flight (ours; the thesis gives no numbers): RMAX at full power, 50 ft, 30 ft/s, 1200 ft leg
# with a 66 ft tall, 3 ft thick, 600 ft wide wall at 600 ft (the case-3 wall, wider), so the
# solutions change while the vehicle flies; LIDAR 400 ft; the climb-limit detector on.
scene:
  name: latency_wall
  description: A 66 ft tall, 3 ft thick, 600 ft wide wall across the line at 600 ft.
  ground: {height: 0 m}
  objects:
    - {name: wall, shape: wall, class: wall, from: [600 ft, -300 ft, 0 ft], to: [600 ft, 300 ft, 0 ft], height: 66 ft, thickness: 3 ft}
vehicle:
  model: rmax
mission:
  start: [0 ft, 0 ft, 50 ft]
  waypoints: [[1200 ft, 0 ft, 50 ft]]
  arrival_tolerance: 10 ft
  arrival_speed: 3 ft/s
run:
  duration: 90 s
  rates: {guidance: 10}
  clearance: {horizontal: 20 ft, vertical: 20 ft}
sensors:
  lidar: {max_range: 400 ft}
guidance:
  plugin: builtin:intoptoa
  intoptoa:
    latency_steps: 0
    horizon:
      cost: tracking
      clearance: 20 ft
      u_min: 0 ft/s
      u_max: 30 ft/s
      v_min: -30 ft/s
      v_max: 30 ft/s
      w_min: -15 ft/s
      w_max: 30 ft/s
      speed_max_horizontal: 30 ft/s
      speed_max: 45 ft/s
      accel_max: [0.3 g, 0.3 g, 0.5 g]
    waypoints: {sensor_range: 400 ft}
    climb_limit: {enabled: true, nominal_limit: 30 ft/s}
  perception:
    grid: {cells: 200, safety_margin: 28.75 ft}
