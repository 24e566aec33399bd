# Fig. 42 (thesis §4.2) by the thesis's mechanism: the chapter-3 time-optimal planner (§3.2.1,
# Eq. 68-76; guidance.intoptoa.mode: time_optimal, docs/intoptoa.md) plans a vertical avoidance
# with the climb-rate limit w_U = 30 ft/s of Eq. 76, attainable at full power; the available
# power is cut so that the vehicle's steady vertical climb saturates at 18 ft/s (~20 ft/s at
# speed); the detector is OFF: the plan
# is flown as made, the vehicle falls behind it and collides. The RMAX model under the adaptive
# controller, whose power hedge knows only what it senses (rotor speed, throttle saturation,
# the Appendix A estimate; docs/controller.md). docs/studies.md, "Climb-rate limit".
#
# What the thesis gives: obstacle 180 ft tall, clearance 20 ft, w_U 30 ft/s (attainable at
# 11,500 lbf ft/s), available power cut to 6,300 lbf ft/s, climb saturated at 18 ft/s, the vehicle
# touches the (virtual) obstacle; Eq. 74: x_safe = nearest face - clearance; Table 1 / Fig. 12:
# 0.3 g horizontal, 0.5 g vertical; the strategy of §3.2.1: keep the approach speed until the
# last moment, then a horizontally non-accelerating avoidance (Eq. 72: level start, x free).
# What we chose (the thesis does not give it):
# - power 0.828 of rated: this RMAX model cannot hover at 6,300/11,500 = 0.548 (it needs 0.619,
#   docs/vehicle.md); 0.828 is where its steady vertical climb saturates at 18 ft/s
#   (`ofnsim trim --curve`: power_fraction_for_18ftps_climb);
# - flight: level at 50 ft and 30 ft/s from x = 0 to 1200 ft; the block's face at 700 ft (the
#   obstacle of Fig. 12 is at 700 ft), 60 ft long, 600 ft wide; known (virtual, as in the
#   thesis's runs) 600 ft before its face;
# - descent limit 30 ft/s, lateral 30 ft/s (the chapter-3 runs, to_base.yaml); pass margin 20 ft;
# - directions auto (Fig. 11): the shorter of the vertical and the horizontal avoidance; the block
#   is 600 ft wide, so at full power the climb is much shorter (6.9 s against ~16 s);
# - 10 Hz guidance; the controller at its defaults (reference model 10 ft/s^2, 50 ft/s: Fig. 45).
# - detector: the controller's vertical reference model and PD gains (its defaults; thesis
#   Fig. 44, Eq. 83), tau 0.1 s and 15 ft/s^2 (thesis); lowering rate ("a preselected rate", not
#   given) 10 ft/s^2 = the controller's vertical reference-model acceleration limit: the limit
#   falls as fast as the controller's reference could slow a climb. (The module default, 1 m/s^2,
#   lowered too slowly for the re-plans to turn in time at 0.65 of rated power: measured.)
# Every planner setting the outcome depends on is stated here (not left to module defaults).
# Variants: climb_limit_ch3_detect.yaml (Fig. 47), climb_limit_ch3_power_steps.yaml (Fig. 48).
scene:
  name: climb_limit_block
  description: A 180 ft tall, 60 ft long, 600 ft wide block across the line, face at 700 ft.
  ground: {height: 0 m}
  objects:
    - {name: block, shape: box, class: building, base: [730 ft, 0 ft, 0 ft], size: [60 ft, 600 ft, 180 ft]}
vehicle:
  model: rmax
  engine: {available_power_fraction: 0.828}
  controller:
    yaw_oscillation: {enabled: false}
mission:
  start: [0 ft, 0 ft, 50 ft]
  waypoints: [[1200 ft, 0 ft, 50 ft]]
  arrival_tolerance: 10 ft
  arrival_speed: 3 ft/s
run:
  duration: 90 s
  rates: {guidance: 10 Hz}
  clearance: {horizontal: 20 ft, vertical: 20 ft}
  stop_on_collision: true
guidance:
  plugin: builtin:intoptoa
  intoptoa:
    mode: time_optimal
    time_optimal:
      base: {cruise_speed: 30 ft/s, max_climb_rate: 30 ft/s, max_descent_rate: 30 ft/s, max_accel: 0.3 g, stop_at_waypoints: false}
      limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], v_max: 30 ft/s, w_min: -30 ft/s, w_max: 30 ft/s, speed_max: 0 ft/s, lag_tau: 0 s, limit_command_accel: false}
      transcription: phases
      solver: {tol: 1e-8, max_iter: 3000, mu_strategy: adaptive}
      clearance: 20 ft
      lateral_clearance: 20 ft
      x_back: 20 ft
      pass_margin: 20 ft
      directions: auto
      source: virtual
      obstacles:
        - {base: [730 ft, 0 ft, 0 ft], size: [60 ft, 600 ft, 180 ft], detect_range: 600 ft}
      climb_limit:
        enabled: false
        nominal_limit: 30 ft/s
        min_limit: 0.5 m/s
        omega: 0.5 rad/s
        zeta: 1
        kp: 2.25
        kd: 3
        max_accel: 10 ft/s^2
        max_climb_rate: 50 ft/s
        max_descent_rate: 6 m/s
        step: 0 s
        filter_tau: 0.1 s
        threshold: 15 ft/s^2
        lower_rate: 10 ft/s^2
        raise_rate: 0.1 m/s^2
        climb_rate_min: 0.3 m/s
        recover_only_when_climbing: true
      climb_replan_drop: 1 ft/s
      climb_replan_period: 0.5 s
