# Thesis §3.3.2, Fig. 34: terrain following at 20 ft/s when the sensor is saturated (the top of
# the obstacle is not seen): the solution slows down to nearly zero and climbs, then resumes.
study: terrain_following
title: "Fig. 34: sensor saturation at 20 ft/s"
assumptions: >-
  Saturation is modelled as a narrow upward field of view (the top beam 5 deg above the
  horizontal), so a 200 ft building seen from low height only shows up to the top beam's hit,
  which rises as the vehicle climbs and closes in. A return of the top beam is taken as
  saturated and raised by saturation_margin = 50 ft (ours; without it the 1 s-old plan flies
  into the face, measured). The run with beams up to 80 deg is the unsaturated reference. Building size, range and the rest as in study_fig31 (ours), x_f free (Eq. 81) with
  horizon_min = R / 2; fig34_saturated_range fixes x_f = x + R.
limits:
  accel_max: [0.3 g, 0.3 g, 0.5 g]
  w_min: -15 ft/s
  w_max: 20 ft/s
discretisation: {spline_order: 6, spline_smoothness: 4, spline_intervals: 5, nodes: 30}
solver: {mu_strategy: monotone, max_iter: 500, tol: 1e-6}
terrain:
  features:
    - {type: block, x0: 500 ft, x1: 600 ft, height: 200 ft}
sensor: {range: 300 ft, fov_up: 80 deg, fov_down: 60 deg, beams: 281, saturation_margin: 50 ft}
clearance: 20 ft
start_z: 20 ft
course_end: 900 ft
replan_period: 1 s
bin: 5 ft
runs:
  - {name: fig34_saturated, speed: 20 ft/s, sensor: {fov_up: 5 deg, beams: 131}}
  - {name: fig34_reference, speed: 20 ft/s}
  - {name: fig34_saturated_range, speed: 20 ft/s, terminal_x: range, sensor: {fov_up: 5 deg, beams: 131}}
