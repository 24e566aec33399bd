# Thesis §3.2.1-3.2.2, Fig. 11-12: time-optimal avoidance of one cuboid through a safe waypoint
# (Eq. 68-76), free initial x, level non-accelerating start and end.
study: time_optimal
title: "Fig. 12 / Fig. 11: time-optimal avoidance of one cuboid"
assumptions: >-
  The thesis gives neither the initial height nor the speed for Fig. 12: we assume z0 = 50 ft
  (the start height of Fig. 14 and 17) and u_cmd = 40 ft/s (Fig. 14's speed), no total-speed
  limit, Table 1's accelerations (a_x, a_y 0.3 g; a_z 0.5 g), descent limit 30 ft/s. Eq. 75 is
  imposed on the acceleration a (the lag of Eq. 71 then does not enter); case fig12_lag also
  bounds the command a_c = a + tau da/dt with tau = 0.3 s. Fig. 11 cases use the Fig. 20
  obstacle sizes (flight test, 10 ft clearance) with x_safe 100 ft before the face.
limits:
  accel_max: [0.3 g, 0.3 g, 0.5 g]
  u_max: 40 ft/s
  v_max: 30 ft/s
  w_min: -30 ft/s
  w_max: 30 ft/s
discretisation: {spline_order: 6, spline_smoothness: 4, spline_intervals: 5, nodes: 30}
cases:
  - name: fig12
    start: {z: 50 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    thesis_t_f: 8.894 s
    closed_form_intervals: [5, 10, 20, 40]
    note: "safe waypoint (680, 0, 220) ft as in the thesis"
  - name: fig12_lag
    start: {z: 50 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {lag_tau: 0.3 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
    note: "as fig12, Eq. 75 also on the command acceleration of Eq. 71 (tau = 0.3 s, assumed)"
  - name: fig12_z0_0
    start: {z: 0 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    thesis_t_f: 8.894 s
    note: "sensitivity: as fig12 from z0 = 0 ft"
  - name: fig11_case0
    start: {z: 50 ft, speed: 40 ft/s}
    obstacle: {x_min: 600 ft, y_min: -200 ft, y_max: 200 ft, height: 350 ft}
    clearance: 10 ft
    x_back: 100 ft
    directions: auto
    note: "Fig. 20 case 0 (600 ft range, 350 ft high, 400 ft wide): flown vertically"
  - name: fig11_case2
    start: {z: 50 ft, speed: 40 ft/s}
    obstacle: {x_min: 600 ft, y_min: -75 ft, y_max: 75 ft, height: 350 ft}
    clearance: 10 ft
    x_back: 100 ft
    directions: auto
    note: "Fig. 20 case 2 (150 ft wide): the thesis's horizontal avoidance case (Fig. 23)"
