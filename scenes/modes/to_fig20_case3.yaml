# Fig. 20 case 3, Fig. 24: obstacle detected at 300 ft, 350 ft high, 400 ft wide; climb limit 30 ft/s, vertical; the
# short detection range: the vehicle collided with the virtual obstacle in the flight test.
# Common choices: to_base.yaml.
extends: to_base.yaml
scene:
  name: fig20_case3
  description: Fig. 20 case 3 obstacle, 100 ft deep (ours), near face at 1500 ft.
  ground: {height: 0 m}
  objects:
    - {name: obstacle, shape: box, class: building, base: [1550 ft, 0 ft, 0 ft], size: [100 ft, 400 ft, 350 ft]}
guidance:
  intoptoa:
    time_optimal:
      obstacles:
        - {base: [1550 ft, 0 ft, 0 ft], size: [100 ft, 400 ft, 350 ft], detect_range: 300 ft}
