# Issue 21: the lagged time-optimal climb of Fig. 12 (Eq. 71, Eq. 75 on the command a_c) over
# the lag time constant tau and the start height, against the shooting reference
# (guidance/studies/reference.h: switching times, each arc in closed form). Not a thesis figure:
# a convergence check of the phases transcription (docs/studies.md). Run:
#   build/ofnstudies scenes/studies/sweep_lag_tau.yaml --out out/lag_tau --no-timing
# The limits and the climb are study_fig12_time_optimal.yaml's (safe waypoint (680, 0, 220) ft,
# 40 ft/s, a_z 0.5 g, climb 30 ft/s); every case reports the thesis basis too.
study: time_optimal
title: "Lagged Fig. 12 climbs over tau and z0 (convergence check)"
assumptions: >-
  tau from 0.02 to 0.5 s (the thesis gives no value for Eq. 71); z0 from 0 to 150 ft (climbs of
  220 to 70 ft), each long enough to reach the climb limit, which the shooting reference and the
  9-phase layout assume (so not tau 0.5 s from 150 ft: its accelerating and decelerating arcs
  alone climb 76 ft).
limits:
  accel_max: [0.5 g, 0.5 g, 0.5 g]
  u_max: 40 ft/s
  v_max: 30 ft/s
  w_min: -30 ft/s
  w_max: 30 ft/s
discretisation: {transcription: phases, spline_order: 6, spline_smoothness: 4, spline_intervals: 5, nodes: 30}
cases:
  - name: tau0.02_z0
    start: {z: 0 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.02 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.02_z10
    start: {z: 10 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.02 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.02_z50
    start: {z: 50 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.02 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.02_z100
    start: {z: 100 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.02 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.02_z150
    start: {z: 150 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.02 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.03_z0
    start: {z: 0 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.03 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.03_z10
    start: {z: 10 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.03 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.03_z50
    start: {z: 50 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.03 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.03_z100
    start: {z: 100 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.03 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.03_z150
    start: {z: 150 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.03 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.05_z0
    start: {z: 0 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.05 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.05_z10
    start: {z: 10 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.05 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.05_z50
    start: {z: 50 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.05 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.05_z100
    start: {z: 100 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.05 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.05_z150
    start: {z: 150 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.05 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.07_z0
    start: {z: 0 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.07 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.07_z10
    start: {z: 10 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.07 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.07_z50
    start: {z: 50 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.07 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.07_z100
    start: {z: 100 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.07 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.07_z150
    start: {z: 150 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.07 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.1_z0
    start: {z: 0 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.1 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.1_z10
    start: {z: 10 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.1 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.1_z50
    start: {z: 50 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.1 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.1_z100
    start: {z: 100 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.1 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.1_z150
    start: {z: 150 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.1 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.15_z0
    start: {z: 0 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.15 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.15_z10
    start: {z: 10 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.15 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.15_z50
    start: {z: 50 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.15 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.15_z100
    start: {z: 100 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.15 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.15_z150
    start: {z: 150 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.15 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.2_z0
    start: {z: 0 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.2 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.2_z10
    start: {z: 10 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.2 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.2_z50
    start: {z: 50 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.2 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.2_z100
    start: {z: 100 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.2 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.2_z150
    start: {z: 150 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.2 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.3_z0
    start: {z: 0 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.3 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.3_z10
    start: {z: 10 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.3 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.3_z50
    start: {z: 50 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.3 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.3_z100
    start: {z: 100 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.3 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.3_z150
    start: {z: 150 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.3 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.5_z0
    start: {z: 0 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.5 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.5_z10
    start: {z: 10 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.5 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.5_z50
    start: {z: 50 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.5 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
  - name: tau0.5_z100
    start: {z: 100 ft, speed: 40 ft/s}
    obstacle: {x_min: 700 ft, height: 200 ft}
    clearance: 20 ft
    directions: vertical
    limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], lag_tau: 0.5 s, limit_command_accel: true}
    thesis_t_f: 8.894 s
