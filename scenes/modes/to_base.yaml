# Thesis §3.2.5 (Fig. 20-27): time-optimal avoidance flown closed loop as a flight mode of the
# INTOPTOA plug-in (guidance.intoptoa.mode: time_optimal, docs/intoptoa.md), the RMAX model under
# the adaptive controller. The common part of the Fig. 20 cases (to_fig20_case*.yaml extend it).
#
# What the thesis gives (Fig. 20, Table 1, §3.2.5): virtual obstacles "transmitted to the vehicle
# while it was flying over the preplanned test trajectory" with a detection trigger: detected
# range, height, width (depth lost with the figure); a_x, a_y within 0.3 g, a_z within 0.5 g,
# climb 30 ft/s (25 and 20 ft/s for case 0); 10 ft vertical clearance; the horizontal clearance
# "approximately set to 100 ft".
# What we chose (the thesis does not give it):
# - flight: level at 100 ft and 30 ft/s along x from (0, 0, 100 ft) to (3000 ft, 0, 100 ft);
#   the obstacle's near face at 1500 ft (detected at 900 ft for a 600 ft range), 100 ft deep;
#   descent limit 30 ft/s; lateral speed limit 30 ft/s; no lag (Eq. 75 on a);
# - the base planner: 30 ft/s, 0.3 g along the legs, fly through;
# - the controller's reference-model limits raised to Table 1's (0.3 g horizontal, 0.5 g
#   vertical) so that they do not cut the command; yaw oscillation off (no LIDAR is needed: the
#   obstacle is virtual, as in the flight test, and also in the scene for the clearance).
# On its own this file flies case 0 (Fig. 20); to_fig*.yaml replace the scene and the obstacle.
scene:
  name: fig20_case0
  description: Fig. 20 case 0 obstacle, 100 ft deep (ours), near face at 1500 ft.
  ground: {height: 0 m}
  objects:
    - {name: obstacle, shape: box, class: building, base: [1550 ft, 0 ft, 0 ft], size: [100 ft, 400 ft, 350 ft]}
vehicle:
  model: rmax
  controller:
    max_accel_horizontal: 0.3 g
    max_accel_vertical: 0.5 g
    yaw_oscillation: {enabled: false}
mission:
  start: [0 ft, 0 ft, 100 ft]
  waypoints: [[3000 ft, 0 ft, 100 ft]]
  arrival_tolerance: 10 ft
  arrival_speed: 3 ft/s
run:
  duration: 200 s
  rates: {guidance: 10 Hz}
  clearance: {horizontal: 10 ft, vertical: 10 ft}
  stop_on_collision: true
guidance:
  plugin: builtin:intoptoa
  intoptoa:
    mode: time_optimal
    time_optimal:
      base: {cruise_speed: 30 ft/s, max_climb_rate: 30 ft/s, max_descent_rate: 30 ft/s, max_accel: 0.3 g, stop_at_waypoints: false}
      limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], v_max: 30 ft/s, w_min: -30 ft/s, w_max: 30 ft/s}
      clearance: 10 ft
      x_back: 100 ft
      directions: vertical
      obstacles:
        - {base: [1550 ft, 0 ft, 0 ft], size: [100 ft, 400 ft, 350 ft], detect_range: 600 ft}
