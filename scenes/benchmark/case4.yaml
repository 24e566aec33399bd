# Benchmark case 4, "cube" (thesis §6.1-6.3, after Mettler et al. 2010;
# ../shared/docs/reproduction.md §1).
#
# Why this geometry: the rule asks for a cube with equal sides between 40 and 66 ft across
# the line. The cube has 66 ft sides (the largest allowed; the published baseline 42.1 s is
# 2.8 s above the unobstructed 39.3 s, so the cube must cost time) and is centred on the line
# (y = 0) at x = 120 ft, i.e. its near face 87 ft from the start (see the offline baseline
# below for why not at mid-course). Going over needs 85.8 ft from x = 62 ft to 178 ft; going
# around needs 58 ft to either side.
#
# Units: the thesis's feet, stored in SI.
# Offline baseline (benchmark issue, `build/ofnsim baseline scenes/benchmark/case4.yaml`, the
# same solver settings for all six cases): 41.957 s, -0.34 % from the published 42.1 s, OVER the
# cube (peak ~103 ft); around it costs 42.006 s. Adjusted: the cube's position along the line.
# At mid-course (x = 165 ft, the first choice) even the largest allowed cube (66 ft) costs only
# 0.7 s (39.773 s, -5.5 %): the 52.8 ft climb fits in the approach. The rule fixes the shape
# (equal sides 40-66 ft, across the line), not the position, so the cube stays 66 ft and
# centred on the line and moves towards the start, where the climb has to happen while the
# vehicle is still accelerating. Measured (66 ft cube centred at x): 165 ft 39.773 s, 120 ft
# 41.957 s, 100 ft 42.455 s (around), 80 ft 43.339 s, 60 ft 45.694 s; 120 ft is the closest.
name: benchmark_case4_cube
description: A 66 ft cube centred on the line at x = 120 ft (near face 87 ft from the start).
ground: {height: 0 m}
objects:
  - name: cube
    shape: box
    class: building
    base: [120 ft, 0 ft, 0 ft]
    size: [66 ft, 66 ft, 66 ft]
benchmark:
  start: [0 ft, 0 ft, 33 ft]
  goal: [330 ft, 0 ft, 33 ft]
  clearance_horizontal: 25 ft
  clearance_vertical: 19.8 ft
  offline_baseline: 41.957 s
  published_baseline: 42.1 s
