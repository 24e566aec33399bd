# Benchmark case 6, "cube baffle" (thesis §6.1-6.3, after Mettler et al. 2010;
# ../shared/docs/reproduction.md §1).
#
# Why this geometry: the rule asks for two cubes staggered on opposite sides of the line,
# each intruding into the clearance corridor of the straight line (not blocking the line
# itself). Both are 50 ft cubes (the published baseline 39.8 s is only 0.5 s above the
# unobstructed 39.3 s, so the detour must be small). Cube A (x = 110 ft) spans y from -60 to
# -10 ft, cube B (x = 220 ft) spans y from +10 to +60 ft: each face is 10 ft from the line,
# 15 ft inside the 25 ft horizontal clearance, and the line at 33 ft is below their 50 ft tops,
# so the straight line violates the clearance box at both. An S-curve of +/-15 ft, a climb
# to 69.8 ft, or a blend of the two clears them.
#
# Units: the thesis's feet, stored in SI.
# Offline baseline (benchmark issue, `build/ofnsim baseline scenes/benchmark/case6.yaml`, the
# same solver settings for all six cases): 39.826 s, +0.07 % from the published 39.8 s, a blend
# of a climb (peak ~89 ft) and a +/-16 ft S-curve. Adjusted: the cube side, 40 -> 50 ft, with the
# faces kept 10 ft from the line (15 ft into the corridor). With 40 ft cubes the optimum simply
# climbs over them (59.8 ft needed) for 39.386 s (-1.04 %; inside the tolerance, but the
# 40 ft cubes cost almost nothing whatever the intrusion: faces at 0 ft 39.464 s, 5 ft 39.437 s).
# Measured (side / face distance): 45 ft / 10 ft 39.751 s, 50 ft / 10 ft 39.826 s, 50 ft / 5 ft
# 40.177 s, 56 ft / 10 ft 39.931 s; 50 ft / 10 ft is the closest.
# Caveat: this case has several local optima of nearly equal time (39.83, 39.99, 40.25 s);
# with 100 or 120 spline intervals the solver reaches 39.989 s and 40.254 s instead (all within
# the rule; docs/benchmark.md). 39.826 s is verified feasible by the 1 ms check.
name: benchmark_case6_cube_baffle
description: Two 50 ft cubes staggered on opposite sides, each 15 ft into the corridor.
ground: {height: 0 m}
objects:
  - name: cube_a
    shape: box
    class: building
    base: [110 ft, -35 ft, 0 ft]
    size: [50 ft, 50 ft, 50 ft]
  - name: cube_b
    shape: box
    class: building
    base: [220 ft, 35 ft, 0 ft]
    size: [50 ft, 50 ft, 50 ft]
benchmark:
  start: [0 ft, 0 ft, 33 ft]
  goal: [330 ft, 0 ft, 33 ft]
  clearance_horizontal: 25 ft
  clearance_vertical: 19.8 ft
  offline_baseline: 39.826 s
  published_baseline: 39.8 s
