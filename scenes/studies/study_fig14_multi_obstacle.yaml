# Thesis §3.2.3, Fig. 14-15: time-optimal avoidance with a middle obstacle as a p-norm path
# constraint (Eq. 77, p = 8) before the main obstacle's safe waypoint (600 ft, 200 ft).
study: multi_obstacle
title: "Fig. 14-15: several obstacles as p-norm path constraints"
assumptions: >-
  Start height 50 ft at 40 ft/s (thesis); the avoidance starts at a free x >= 0 (Eq. 72) and
  the level cruise before it must not cross an obstacle (so x0 <= x_c - extent at 50 ft).
  Not in the thesis: the middle obstacle's half length (25 ft) and half width (100 ft,
  irrelevant in the vertical plane), the clearance (20 ft, Fig. 12's: Eq. 77 adds it to a, b
  and c; the *_no_clearance cases take the heights as given, the previous reading), the
  acceleration bounds (Table 1), the descent limit (30 ft/s) and u_max = 50 ft/s (the
  total-speed bound). Climb <= 30 ft/s and total speed <= 50 ft/s are the thesis's. Solved with
  the thesis basis: the phases (3, free durations) stop at other local optima with an Eq. 77
  obstacle and, with nodes only on the obstacle rows, let long phases cut through it between
  nodes (docs/studies.md); their t_f is reported beside.
limits:
  accel_max: [0.3 g, 0.3 g, 0.5 g]
  u_max: 50 ft/s
  w_min: -30 ft/s
  w_max: 30 ft/s
  speed_max: 50 ft/s
discretisation: {transcription: thesis_basis, spline_order: 6, spline_smoothness: 4, spline_intervals: 5, nodes: 40}
solver: {mu_strategy: monotone}  # adaptive stalls in fig15c (measured: 28.8-39.9 s, inside the obstacle)
start: {x_min: 0 ft, z: 50 ft, speed: 40 ft/s}
target: {x: 600 ft, z: 200 ft}
p: 8
obstacle_half_length: 25 ft
obstacle_half_width: 100 ft
obstacle_clearance: 20 ft
cases:
  - {name: fig14a_none, obstacles: [], note: "no middle obstacle (t_f not legible in the text)"}
  - {name: fig14b_50ft_at_400, obstacles: [{x: 400 ft, height: 50 ft}], thesis_t_f: 9.214 s}
  - {name: fig14c_150ft_at_300, obstacles: [{x: 300 ft, height: 150 ft}], thesis_t_f: 11.514 s}
  - {name: fig15a_75ft_at_200, obstacles: [{x: 200 ft, height: 75 ft}], thesis_t_f: 11.704 s}
  - {name: fig15b_100ft_at_200, obstacles: [{x: 200 ft, height: 100 ft}], thesis_t_f: 12.425 s}
  - {name: fig15c_200ft_at_200, obstacles: [{x: 200 ft, height: 200 ft}], thesis_t_f: 16.374 s}
  - {name: fig14b_50ft_at_400_no_clearance, obstacle_clearance: 0 ft, obstacles: [{x: 400 ft, height: 50 ft}], thesis_t_f: 9.214 s}
  - {name: fig14c_150ft_at_300_no_clearance, obstacle_clearance: 0 ft, obstacles: [{x: 300 ft, height: 150 ft}], thesis_t_f: 11.514 s}
  - {name: fig15a_75ft_at_200_no_clearance, obstacle_clearance: 0 ft, obstacles: [{x: 200 ft, height: 75 ft}], thesis_t_f: 11.704 s}
  - {name: fig15b_100ft_at_200_no_clearance, obstacle_clearance: 0 ft, obstacles: [{x: 200 ft, height: 100 ft}], thesis_t_f: 12.425 s}
  - {name: fig15c_200ft_at_200_no_clearance, obstacle_clearance: 0 ft, obstacles: [{x: 200 ft, height: 200 ft}], thesis_t_f: 16.374 s}
