# Fig. 20 case 2, Fig. 23: obstacle detected at 600 ft, 350 ft high, 150 ft wide; climb limit 30 ft/s; the thesis's
# horizontal avoidance case.
# Common choices: to_base.yaml.
extends: to_base.yaml
scene:
  name: fig20_case2
  description: Fig. 20 case 2 obstacle, 100 ft deep (ours), near face at 1500 ft.
  ground: {height: 0 m}
  objects:
    - {name: obstacle, shape: box, class: building, base: [1550 ft, 0 ft, 0 ft], size: [100 ft, 150 ft, 350 ft]}
guidance:
  intoptoa:
    time_optimal:
      directions: horizontal
      obstacles:
        - {base: [1550 ft, 0 ft, 0 ft], size: [100 ft, 150 ft, 350 ft], detect_range: 600 ft}
