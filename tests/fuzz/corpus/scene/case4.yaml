# Benchmark case 4, "cube" (thesis §6.1-6.3, after Mettler et al. 2010;
# ../shared/docs/reproduction.md §1).
#
# Why this geometry: the rule asks for a cube with equal sides between 40 and 66 ft across
# the line. The cube has 66 ft sides (the largest allowed; the published baseline 42.1 s is
# 2.8 s above the unobstructed 39.3 s, so the cube must cost time, and a cube as tall as the
# benchmark allows makes both going over (85.8 ft for 116 ft of the course) and going around
# (58 ft to either side) expensive), centred on the line at mid-course (x = 165 ft, y = 0).
#
# Units: the thesis's feet, stored in SI. First values: the offline time-optimal baseline
# (benchmark issue) tunes the side within 40-66 ft to reproduce 42.1 s within 1.5 % and
# records its result in `offline_baseline`.
name: benchmark_case4_cube
description: A 66 ft cube centred on the line at mid-course.
ground: {height: 0 m}
objects:
  - name: cube
    shape: box
    class: building
    base: [165 ft, 0 ft, 0 ft]
    size: [66 ft, 66 ft, 66 ft]
benchmark:
  start: [0 ft, 0 ft, 33 ft]
  goal: [330 ft, 0 ft, 33 ft]
  clearance_horizontal: 25 ft
  clearance_vertical: 19.8 ft
  published_baseline: 42.1 s
