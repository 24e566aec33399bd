# Fig. 42 (thesis §4.2): collision with an overestimated climb-rate limit, detector OFF.
# Closed loop: RMAX model under the adaptive controller, the vertical LIDAR, the obstacle grid and
# INTOPTOA (builtin:intoptoa). docs/studies.md, section "Climb-rate limit".
#
# What the thesis gives: obstacle 180 ft tall, clearance 20 ft, climb-rate limit in the optimiser
# 30 ft/s (attainable at 11,500 lbf ft/s), available power cut to 6,300 lbf ft/s, climb saturated
# at 18 ft/s, the vehicle touches the obstacle.
# What we chose (the thesis does not give it):
# - power: this RMAX model cannot hover at 6,300/11,500 = 0.548 of its power (it needs 0.619,
#   docs/vehicle.md), so the power is set by the thesis's EFFECT instead: 0.828 of rated power is
#   the fraction at which this model's steady vertical climb saturates at 18 ft/s
#   (`ofnsim trim --curve`: power_fraction_for_18ftps_climb). At 30 ft/s forward the steady climb
#   limit at that power is ~20 ft/s (forward flight needs less power).
# - flight: level at 50 ft, 30 ft/s, obstacle a 180 ft tall, 60 ft long, 600 ft wide block whose
#   face is at x = 700 ft (the obstacle of Fig. 12 is also at 700 ft), 200 ft LIDAR range (the
#   thesis's nominal range, docs/sensors.md). Acceleration limits of Table 1 (0.3 g horizontal,
#   0.5 g vertical); descent 15 ft/s (Fig. 31-33).
# - 400 ft LIDAR range and a 200-cell grid (152 m, 122 m ahead): the 180 ft top is in view from
#   ~115 m, so the late start of the climb is the optimiser's (climb limit), not the sensor's.
# - grid safety margin 28.75 ft = the 20 ft horizontal clearance + 8.75 ft, the width by which
#   the Eq. 88 averaging window lowers the surface at the edge of the filled region (the rule of
#   scenes/benchmark/bench.yaml). With 3 m the averaged surface 2 m before the face was ~16 m
#   below the top and the vehicle slid into the face (measured).
# Variants: climb_limit_detect.yaml (Fig. 47, detector on), climb_limit_power_steps.yaml (Fig. 48).
# scripts/sweeps/climb_power.sh varies vehicle.engine.available_power_fraction on this file.
scene:
  name: climb_limit_block
  description: A 180 ft tall, 60 ft long, 600 ft wide block across the line, face at 700 ft.
  ground: {height: 0 m}
  objects:
    - {name: block, shape: box, class: building, base: [730 ft, 0 ft, 0 ft], size: [60 ft, 600 ft, 180 ft]}
vehicle:
  model: rmax
  engine: {available_power_fraction: 0.828}
mission:
  start: [0 ft, 0 ft, 50 ft]
  waypoints: [[1200 ft, 0 ft, 50 ft]]
  arrival_tolerance: 10 ft
  arrival_speed: 3 ft/s
run:
  duration: 90 s
  rates: {guidance: 5}
  clearance: {horizontal: 20 ft, vertical: 20 ft}
  stop_on_collision: true
sensors:
  lidar: {max_range: 400 ft}
guidance:
  plugin: builtin:intoptoa
  intoptoa:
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
      # Stated so that the outcome does not follow module defaults (issue 20; the values of
      # 2026-12-22): Eq. 84 weights, V_tL, the basis, collocation points, lag, terminal rows.
      cost_scale: [30 m, 10 m, 10 m]
      speed_min: 0 m/s
      spline_order: 6
      spline_smoothness: 4
      spline_intervals: 5
      collocation_points: 30
      lag_tau: [0.3 s, 0.3 s, 0.3 s]
      limit_command_accel: false
      terminal_accel: free
      terminal_z_fixed: false
      t_f_min: 0.5 s
      t_f_max: 120 s
    solver: {backend: ipopt, tol: 1e-6, acceptable_tol: 1e-4, acceptable_iter: 5, constr_viol_tol: 1e-4, max_iter: 100, hessian: exact, mu_strategy: monotone, mu_init: 0.1, bound_push: 0.01, sqp_warm_start: true}
    waypoints: {sensor_range: 400 ft, arrival_radius: 10 m, obstacle_margin: 10 m, min_horizon: 20 m, stop_at_goal: true}
    climb_limit: {enabled: false, nominal_limit: 30 ft/s, omega: 0.5 rad/s, zeta: 1, kp: 2.25, kd: 3, max_accel: 10 ft/s^2, max_climb_rate: 50 ft/s, max_descent_rate: 6 m/s, step: 0 s, filter_tau: 0.1 s, threshold: 15 ft/s^2, lower_rate: 1 m/s^2, raise_rate: 0.1 m/s^2}
    latency_steps: 1
    execution: async
    initial_guess: straight
    retry_cold: true
    accept_feasible_violation: 1e-3
  perception:
    grid: {cells: 200, safety_margin: 28.75 ft}
