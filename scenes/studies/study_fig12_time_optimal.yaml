# Thesis §3.2.1-3.2.2, Fig. 11-12: time-optimal avoidance of one cuboid through a safe waypoint
# (Eq. 68-76), free initial x, level non-accelerating start and end.
study: time_optimal
title: "Fig. 12 / Fig. 11: time-optimal avoidance of one cuboid"
assumptions: >-
  The thesis gives neither the initial height nor the speed for Fig. 12. With x(0) free (Eq. 72)
  and Eq. 75 on the acceleration, t_f depends only on the climb, t_f = dz / w_U + w_U / a_z, so
  the thesis's 8.894 s means dz = 211 ft: we start at z0 = 10 ft (dz = 210 ft); 50 ft and 0 ft
  are sensitivity rows. u_cmd = 40 ft/s (Fig. 14's speed), no total-speed limit, Table 1's
  accelerations (a_x, a_y 0.3 g; a_z 0.5 g), descent limit 30 ft/s. Eq. 75 is imposed on the
  acceleration a (the lag of Eq. 71 then does not enter); the fig12_lag cases also bound the
  command a_c = a + tau da/dt with tau = 0.3 s (assumed). Fig. 11 cases use the Fig. 20 obstacle
  sizes (flight test, 10 ft clearance) with x_safe 100 ft before the face, from 50 ft.
  Transcription: the phases (docs/studies.md); every case also reports the thesis basis
  (one k 6, s 4, l 5 B-spline, 30 nodes).
limits:
  accel_max: [0.5 g, 0.5 g, 0.5 g]
  u_max: 40 ft/s
  v_max: 30 ft/s
  w_min: -30 ft/s
  w_max: 30 ft/s
discretisation: {transcription: phases, spline_order: 6, spline_smoothness: 4, spline_intervals: 5, nodes: 30}
cases:
  - name: fig12
    start: {z: 10 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g]}
    thesis_t_f: 8.894 s
    check_thesis_intervals: [5, 10, 20, 40]
    check_phase_intervals: [1, 2]
    note: "safe waypoint (680, 0, 220) ft as in the thesis; z0 = 10 ft (dz 210 ft)"
  - name: fig12_z0_50
    start: {z: 50 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g]}
    thesis_t_f: 8.894 s
    check_thesis_intervals: [5, 10, 20, 40]
    check_phase_intervals: [1, 2]
    note: "sensitivity: as fig12 from z0 = 50 ft (the previous assumption)"
  - name: fig12_z0_0
    start: {z: 0 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g]}
    thesis_t_f: 8.894 s
    check_phase_intervals: [1]
    note: "sensitivity: as fig12 from z0 = 0 ft"
  - name: fig12_lag
    start: {z: 10 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.3 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
    check_thesis_intervals: [5, 10, 20, 40]
    check_phase_intervals: [1, 2]
    reference_intervals: [500, 1000]
    note: "as fig12, Eq. 75 also on the command acceleration of Eq. 71 (tau = 0.3 s, assumed)"
  - name: fig12_lag_z0_50
    start: {z: 50 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.3 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
    check_phase_intervals: [2]
    reference_intervals: [1000]
    note: "sensitivity: fig12_lag from z0 = 50 ft"
  - name: fig11_case0
    start: {z: 50 ft, speed: 40 ft/s}
    obstacle: {x_min: 600 ft, y_min: -200 ft, y_max: 200 ft, height: 350 ft}
    clearance: 10 ft
    x_back: 100 ft
    directions: auto
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g]}
    note: "Fig. 20 case 0 (600 ft range, 350 ft high, 400 ft wide): flown vertically"
  - name: fig11_case2
    start: {z: 50 ft, speed: 40 ft/s}
    obstacle: {x_min: 600 ft, y_min: -75 ft, y_max: 75 ft, height: 350 ft}
    clearance: 10 ft
    x_back: 100 ft
    directions: auto
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g]}
    note: "Fig. 20 case 2 (150 ft wide): the thesis's horizontal avoidance case (Fig. 23)"
