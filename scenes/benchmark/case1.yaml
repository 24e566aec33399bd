# Benchmark case 1, "out and back" (thesis §6.1-6.3, after Mettler et al. 2010;
# ../shared/docs/reproduction.md §1).
#
# Why this geometry: case 1 has no obstacle. The vehicle flies from the start to a turn point
# 330 ft ahead along +x and returns to the start, at rest at both ends; the published
# time-optimal baseline is 78.8 s. Only a ground plane (class ground, ignored by clearance
# queries) is present, so the straight out-and-back line never violates the clearance box.
#
# Units: the thesis's feet (330 ft = 100.584 m); every length carries its unit and is stored
# in SI. The published times look like metric originals (100 m, 3 m/s); the 0.6 % difference
# is left to the offline baseline, which records the time it finds on this scene below.
# Offline baseline (benchmark issue, `build/ofnsim baseline scenes/benchmark/case1.yaml`, the
# same solver settings for all six cases): 78.215 s, -0.74 % from the published 78.8 s (within
# the +/-1.5 % of the reconstruction rule). Nothing was adjusted: there is no obstacle. The two
# legs are flown rest to rest, which is exact here (the x motion alone must stop at the turn
# point, and 2 x (330/10 + 10/1.64) = 78.20 s is its minimum in feet; the metric 2 x 39.33 =
# 78.67 s would be the published figure's origin).
name: benchmark_case1_out_and_back
description: No obstacle; out to 330 ft along +x and back to the start at 33 ft.
ground: {height: 0 m}
benchmark:
  start: [0 ft, 0 ft, 33 ft]
  turn: [330 ft, 0 ft, 33 ft]
  goal: [0 ft, 0 ft, 33 ft]
  clearance_horizontal: 25 ft
  clearance_vertical: 19.8 ft
  offline_baseline: 78.215 s
  published_baseline: 78.8 s
