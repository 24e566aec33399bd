# Fig. 48 (thesis §4.3.3) by the chapter-3 planner: three blocks, the available power lowered in
# two steps, the detector on. Same vehicle, flight and planner as climb_limit_ch3_detect.yaml.
# Thesis: 11,500 -> 8,500 lbf ft/s before the first obstacle, 6,500 lbf ft/s before the third;
# the limit drops at the first obstacle, recovers a little at the second, drops again at the
# third. Obstacle sizes and event times are not given.
# Power mapping (ours, as climb_limit_power_steps.yaml): the thesis's cuts as shares of its
# Fig. 42 cut (11,500 -> 6,300, which is 1 -> 0.828 here): 8,500 -> 0.901, 6,500 -> 0.835.
# Obstacles (ours): blocks 180, 120 and 180 ft tall (60 ft long, 600 ft wide), faces at 700,
# 1500 and 2300 ft, each known 600 ft before its face. Events: 0.901 at 10 s, 0.835 at 70 s.
extends: climb_limit_ch3_detect.yaml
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
guidance:
  intoptoa:
    time_optimal:
      obstacles:
        - {base: [730 ft, 0 ft, 0 ft], size: [60 ft, 600 ft, 180 ft], detect_range: 600 ft}
        - {base: [1530 ft, 0 ft, 0 ft], size: [60 ft, 600 ft, 120 ft], detect_range: 600 ft}
        - {base: [2330 ft, 0 ft, 0 ft], size: [60 ft, 600 ft, 180 ft], detect_range: 600 ft}
events:
  - {t: 10 s, set: {vehicle.available_power_fraction: 0.901}}
  - {t: 70 s, set: {vehicle.available_power_fraction: 0.835}}
