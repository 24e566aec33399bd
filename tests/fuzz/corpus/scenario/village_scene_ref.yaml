scene: scenes/village.yaml
vehicle: {model: point_mass, tau: [0.3, 0.3, 0.3]}
guidance: {plugin: builtin:waypoints, cruise_speed: 10 ft/s, max_accel: 1.64 ft/s^2}
run: {duration: 60 s, base_step: 0.01 s, rates: {guidance: 10 Hz, control: 100 Hz, log: 10 Hz}}
