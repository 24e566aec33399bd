# The common part of the terrain-following flight-mode scenarios (tf_*.yaml): RMAX model under
# the adaptive controller, the vertical LIDAR, guidance.intoptoa.mode terrain_following
# (docs/intoptoa.md). Thesis: clearance 20 ft, climb <= 20 ft/s, descent <= 15 ft/s (Fig. 31-33);
# ours: a 300 ft LIDAR range, yaw oscillation off (the contour is in the leg's vertical plane),
# replanning every 1 s from the command, x_f free in [x + 150 ft, x + 300 ft] (Eq. 81; the lower
# bound: docs/studies.md), Table 1's accelerations, start at rest. On its own: flat ground.
scene:
  name: tf_flat
  description: Flat ground (the tf_*.yaml files replace the scene).
  ground: {height: 0 m}
vehicle:
  model: rmax
  controller:
    max_accel_horizontal: 0.3 g
    max_accel_vertical: 0.5 g
    yaw_oscillation: {enabled: false}
mission:
  start: [0 ft, 0 ft, 20 ft]
  waypoints: [[1400 ft, 0 ft, 40 ft]]
  arrival_tolerance: 10 ft
  arrival_speed: 3 ft/s
run:
  duration: 400 s
  rates: {guidance: 10 Hz}
  clearance: {horizontal: 20 ft, vertical: 20 ft}
  stop_on_collision: true
sensors:
  lidar: {max_range: 300 ft}
guidance:
  plugin: builtin:intoptoa
  intoptoa:
    mode: terrain_following
    terrain_following:
      base: {cruise_speed: 20 ft/s, max_climb_rate: 20 ft/s, max_descent_rate: 15 ft/s, max_accel: 0.3 g, stop_at_waypoints: false}
      limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], w_min: -15 ft/s, w_max: 20 ft/s}
      clearance: 20 ft
      range: 300 ft
      terminal_x: free
      horizon_min: 150 ft
      replan_period: 1 s
      bin: 5 ft
      corridor_half_width: 10 ft
