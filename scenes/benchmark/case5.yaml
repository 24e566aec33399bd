# Benchmark case 5, "wall baffle" (thesis §6.1-6.3, after Mettler et al. 2010;
# ../shared/docs/reproduction.md §1).
#
# Why this geometry: the rule asks for two thin 66 ft walls perpendicular to the line, from
# opposite sides, staggered along it, each blocking the straight line. Wall A (x = 110 ft)
# comes from the -y side and reaches 40 ft past the line (y from -100 to +40 ft); wall B
# (x = 220 ft) comes from the +y side (y from -40 to +100 ft). Each is 3 ft thick and 66 ft
# tall and cuts the straight line. A slalom must pass A's end at y > 65 ft and B's at
# y < -65 ft; going over must stay above 85.8 ft from x = 85 ft to 245 ft. The 110 ft
# spacing (1/3 and 2/3 of the course) leaves the climb too little room, which is the small
# penalty of the published baseline (41.7 s against 39.3 s).
#
# Units: the thesis's feet, stored in SI.
# Offline baseline (benchmark issue, `build/ofnsim baseline scenes/benchmark/case5.yaml`, the
# same solver settings for all six cases): 41.392 s, -0.74 % from the published 41.7 s, OVER both
# walls (peak ~112 ft). The guesses that start around the walls end either over both (the same
# 41.392 s) or around wall A's far end (y = -125 ft) and over B (49.0 s); the slalom past both
# open ends (a 130 ft swing in 110 ft) is slower still. Nothing was adjusted (spacing and reach
# as first chosen).
name: benchmark_case5_wall_baffle
description: Two staggered 66 ft walls from opposite sides, each across the line.
ground: {height: 0 m}
objects:
  - name: wall_a
    shape: wall
    class: wall
    from: [110 ft, -100 ft, 0 ft]
    to: [110 ft, 40 ft, 0 ft]
    height: 66 ft
    thickness: 3 ft
  - name: wall_b
    shape: wall
    class: wall
    from: [220 ft, -40 ft, 0 ft]
    to: [220 ft, 100 ft, 0 ft]
    height: 66 ft
    thickness: 3 ft
benchmark:
  start: [0 ft, 0 ft, 33 ft]
  goal: [330 ft, 0 ft, 33 ft]
  clearance_horizontal: 25 ft
  clearance_vertical: 19.8 ft
  offline_baseline: 41.392 s
  published_baseline: 41.7 s
