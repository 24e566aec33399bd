scene:
  ground: {height: 0 ft}
  objects:
    - {name: wall, shape: wall, start: [50, -20, 0], end: [50, 20, 0], height: 15 ft, thickness: 1 ft}
    - {name: t, shape: tree, base: [80, 5, 0], height: 40 ft, crown_radius: 10 ft, trunk_radius: 1 ft}
vehicle: {model: point_mass, tau: [0.3, 0.3, 0.3]}
guidance: {plugin: builtin:waypoints, cruise_speed: 10 ft/s, max_accel: 1.64 ft/s^2}
mission: {start: [0, 0, 33 ft], waypoints: [[330 ft, 0, 33 ft]], arrival_tolerance: 1 m}
events:
  - {t: 30 s, set: {vehicle.max_speed_horizontal: 2 m/s}}
run: {duration: 120 s, base_step: 0.01 s, seed: 1, rates: {guidance: 10 Hz, control: 100 Hz, log: 10 Hz}}
