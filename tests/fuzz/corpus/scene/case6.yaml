# Benchmark case 6, "cube baffle" (thesis §6.1-6.3, after Mettler et al. 2010;
# ../shared/docs/reproduction.md §1).
#
# Why this geometry: the rule asks for two cubes staggered on opposite sides of the line,
# each intruding into the clearance corridor of the straight line (not blocking the line
# itself). Both are 40 ft cubes (the smallest allowed side: the published baseline 39.8 s is
# only 0.5 s above the unobstructed 39.3 s, so the detour must be small). Cube A (x = 110 ft)
# spans y from -50 to -10 ft, cube B (x = 220 ft) spans y from +10 to +50 ft: each face is
# 10 ft from the line, 15 ft inside the 25 ft horizontal clearance, and the line at 33 ft is
# below their 40 ft tops, so the straight line violates the clearance box at both. A gentle
# S-curve of +/-15 ft (or a 27 ft climb to 59.8 ft) clears them.
#
# Units: the thesis's feet, stored in SI. First values: the offline time-optimal baseline
# (benchmark issue) fixes the intrusion depth; its result goes in `offline_baseline`.
name: benchmark_case6_cube_baffle
description: Two 40 ft cubes staggered on opposite sides, each 15 ft into the corridor.
ground: {height: 0 m}
objects:
  - name: cube_a
    shape: box
    class: building
    base: [110 ft, -30 ft, 0 ft]
    size: [40 ft, 40 ft, 40 ft]
  - name: cube_b
    shape: box
    class: building
    base: [220 ft, 30 ft, 0 ft]
    size: [40 ft, 40 ft, 40 ft]
benchmark:
  start: [0 ft, 0 ft, 33 ft]
  goal: [330 ft, 0 ft, 33 ft]
  clearance_horizontal: 25 ft
  clearance_vertical: 19.8 ft
  published_baseline: 39.8 s
