# Benchmark case 2, "point" (thesis §6.1-6.3, after Mettler et al. 2010;
# ../shared/docs/reproduction.md §1).
#
# Why this geometry: the rule asks for a thin pole, diameter <= 3 ft and 66 ft tall (the
# benchmark's height limit), across the straight line. The pole stands at mid-course
# (x = 165 ft) exactly on the line (y = 0), 3 ft in diameter, so the straight line passes
# through it and violates the 25 ft / 19.8 ft clearance box for about 53 ft of its length.
# Published time-optimal baseline: 39.3 s (= 100/3 + 3/0.5 s, the unobstructed minimum, so a
# small side-step or climb costs almost nothing).
#
# Units: the thesis's feet, stored in SI.
# Offline baseline (benchmark issue, `build/ofnsim baseline scenes/benchmark/case2.yaml`, the
# same solver settings for all six cases): 39.138 s, -0.41 % from the published 39.3 s. It goes
# OVER the pole (peak ~92 ft): the 52.8 ft climb fits the approach at 5 ft/s and costs 0.04 s
# over the unobstructed 39.098 s, while going around (26.5 ft to the side) costs 39.559 s.
# Nothing was adjusted (position and size as first chosen): any pole of the rule's shape on the
# line gives the unobstructed time plus a few hundredths, i.e. the published 39.3 s within the
# rule's tolerance (the 0.2 s difference is the feet/metric one: 100/3 + 3/0.5 = 39.33 s).
name: benchmark_case2_point
description: A 3 ft pole, 66 ft tall, on the straight line at mid-course.
ground: {height: 0 m}
objects:
  - name: pole
    shape: cylinder
    class: pole
    base: [165 ft, 0 ft, 0 ft]
    radius: 1.5 ft
    height: 66 ft
benchmark:
  start: [0 ft, 0 ft, 33 ft]
  goal: [330 ft, 0 ft, 33 ft]
  clearance_horizontal: 25 ft
  clearance_vertical: 19.8 ft
  offline_baseline: 39.138 s
  published_baseline: 39.3 s
