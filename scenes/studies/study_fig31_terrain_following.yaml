# Thesis §3.3, Fig. 31-33: continuous vertical avoidance (terrain following) by receding-horizon
# optimisation over the sensed contour: cost Eq. 79, path constraint Eq. 82, free final time,
# horizon end x_f free within the sensor range (Eq. 81).
study: terrain_following
title: "Fig. 31-33: terrain following at 10, 20 and 30 ft/s"
assumptions: >-
  The thesis's terrain profile, sensor range and field of view are lost with the figures: the
  profile below (two hills and two buildings), a 300 ft range scanner with beams from 60 deg
  below to 30 deg above the horizontal, a 1 s replanning period and exact tracking of the
  command are ours. Clearance 20 ft, climb <= 20 ft/s and descent <= 15 ft/s are the thesis's;
  accelerations are Table 1's. Eq. 81's x_f is free, x_f <= x + R; since the integrand of Eq. 79
  is positive (>= r_s) a shorter horizon always costs less, so x_f needs a lower bound the thesis
  does not state: horizon_min = R / 2 = 150 ft (ours; with 0 the horizon collapses to ~3 ft and
  the run stalls, measured). The *_range runs fix x_f = x + R (ofnsim's earlier simplification).
limits:
  accel_max: [0.3 g, 0.3 g, 0.5 g]
  w_min: -15 ft/s
  w_max: 20 ft/s
discretisation: {spline_order: 6, spline_smoothness: 4, spline_intervals: 5, nodes: 30}
solver: {mu_strategy: monotone, max_iter: 500, tol: 1e-6}
terrain:
  features:
    - {type: bump, x0: 150 ft, x1: 450 ft, height: 60 ft}
    - {type: block, x0: 600 ft, x1: 680 ft, height: 100 ft}
    - {type: bump, x0: 850 ft, x1: 1050 ft, height: 40 ft}
    - {type: block, x0: 1150 ft, x1: 1200 ft, height: 70 ft}
sensor: {range: 300 ft, fov_up: 30 deg, fov_down: 60 deg, beams: 241}
clearance: 20 ft
start_z: 20 ft
course_end: 1400 ft
replan_period: 1 s
bin: 5 ft
runs:
  - {name: fig31_10ftps, speed: 10 ft/s}
  - {name: fig32_20ftps, speed: 20 ft/s}
  - {name: fig33_30ftps, speed: 30 ft/s}
  - {name: fig31_10ftps_range, speed: 10 ft/s, terminal_x: range}
  - {name: fig32_20ftps_range, speed: 20 ft/s, terminal_x: range}
  - {name: fig33_30ftps_range, speed: 30 ft/s, terminal_x: range}
