# Fig. 48 (thesis §4.3.3): three obstacles with the available power lowered in two steps, the
# climb-rate limit detector on. Same vehicle, flight, sensor and planner as climb_limit.yaml.
#
# Thesis: 11,500 -> 8,500 lbf ft/s (before the first obstacle), then 6,500 lbf ft/s before the
# third; the limit drops at the first obstacle, recovers a little at the second, drops again at
# the third. Obstacle sizes and event times are not given.
# Power mapping (ours): the thesis's cuts are taken as shares of its Fig. 42 cut (11,500 ->
# 6,300, which we map to 1 -> 0.828 of rated power, climb_limit.yaml): 8,500 is 3,000/5,200 =
# 0.577 of that cut -> 1 - 0.577 x 0.172 = 0.901; 6,500 is 0.962 of it -> 0.835.
# Obstacles (ours): blocks 180, 120 and 180 ft tall (60 ft long, 600 ft wide), faces at 700,
# 1500 and 2300 ft. Events: power 0.901 at 10 s (before the first obstacle is seen), 0.835 at
# 70 s (after the second obstacle is passed, before the third is in view).
extends: climb_limit_detect.yaml
scene:
  name: climb_limit_three_blocks
  description: Three blocks across the line (180, 120, 180 ft tall), faces at 700, 1500, 2300 ft.
  ground: {height: 0 m}
  objects:
    - {name: block1, shape: box, class: building, base: [730 ft, 0 ft, 0 ft], size: [60 ft, 600 ft, 180 ft]}
    - {name: block2, shape: box, class: building, base: [1530 ft, 0 ft, 0 ft], size: [60 ft, 600 ft, 120 ft]}
    - {name: block3, shape: box, class: building, base: [2330 ft, 0 ft, 0 ft], size: [60 ft, 600 ft, 180 ft]}
vehicle:
  engine: {available_power_fraction: 1.0}
mission:
  waypoints: [[2800 ft, 0 ft, 50 ft]]
run:
  duration: 150 s
events:
  - {t: 10 s, set: {vehicle.available_power_fraction: 0.901}}
  - {t: 70 s, set: {vehicle.available_power_fraction: 0.835}}
