# Benchmark case 3, "wall" (thesis §6.1-6.3, after Mettler et al. 2010;
# ../shared/docs/reproduction.md §1).
#
# Why this geometry: the rule asks for a wall <= 3 ft thick, 66 ft tall and at least 200 ft
# wide across the line, wide enough to fill a 200 ft range sensor's lateral view (the
# situation of flight test 1, which went around it in 72 s). The wall is 3 ft thick, 66 ft
# tall and exactly 200 ft wide (y from -100 ft to +100 ft), centred at mid-course
# (x = 165 ft), perpendicular to the line. Going over needs 66 + 19.8 = 85.8 ft, a 52.8 ft
# climb that fits in the approach at 5 ft/s, which is why the published time-optimal baseline
# (39.3 s) equals the unobstructed minimum.
#
# Units: the thesis's feet, stored in SI.
# Offline baseline (benchmark issue, `build/ofnsim baseline scenes/benchmark/case3.yaml`, the
# same solver settings for all six cases): 39.138 s, -0.41 % from the published 39.3 s, OVER the
# wall (peak ~92 ft); around it (200 ft wide) costs 48.2 s. Nothing was adjusted.
name: benchmark_case3_wall
description: A 3 ft thick, 66 ft tall, 200 ft wide wall across the line at mid-course.
ground: {height: 0 m}
objects:
  - name: wall
    shape: wall
    class: wall
    from: [165 ft, -100 ft, 0 ft]
    to: [165 ft, 100 ft, 0 ft]
    height: 66 ft
    thickness: 3 ft
benchmark:
  start: [0 ft, 0 ft, 33 ft]
  goal: [330 ft, 0 ft, 33 ft]
  clearance_horizontal: 25 ft
  clearance_vertical: 19.8 ft
  offline_baseline: 39.138 s
  published_baseline: 39.3 s
