# Fig. 20 case 0, Fig. 25: obstacle detected at 600 ft, 350 ft high, 400 ft wide; climb limit 25 ft/s (Table 1).
# Common choices: to_base.yaml.
extends: to_base.yaml
scene:
  name: fig20_case0_25ftps
  description: Fig. 20 case 0 obstacle, 100 ft deep (ours), near face at 1500 ft.
  ground: {height: 0 m}
  objects:
    - {name: obstacle, shape: box, class: building, base: [1550 ft, 0 ft, 0 ft], size: [100 ft, 400 ft, 350 ft]}
guidance:
  intoptoa:
    time_optimal:
      limits: {w_max: 25 ft/s}
      obstacles:
        - {base: [1550 ft, 0 ft, 0 ft], size: [100 ft, 400 ft, 350 ft], detect_range: 600 ft}
