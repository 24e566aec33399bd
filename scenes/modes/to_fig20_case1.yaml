# Fig. 20 case 1, Fig. 22: obstacle detected at 600 ft, 400 ft high, 500 ft wide; climb limit 30 ft/s, vertical.
# Common choices: to_base.yaml.
extends: to_base.yaml
scene:
  name: fig20_case1
  description: Fig. 20 case 1 obstacle, 100 ft deep (ours), near face at 1500 ft.
  ground: {height: 0 m}
  objects:
    - {name: obstacle, shape: box, class: building, base: [1550 ft, 0 ft, 0 ft], size: [100 ft, 500 ft, 400 ft]}
guidance:
  intoptoa:
    time_optimal:
      obstacles:
        - {base: [1550 ft, 0 ft, 0 ft], size: [100 ft, 500 ft, 400 ft], detect_range: 600 ft}
