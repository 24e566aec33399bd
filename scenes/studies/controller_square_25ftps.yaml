extends: controller_square_15ftps.yaml
name: controller_square_25ftps
description: 100 m square at 25 ft/s, yaw oscillation 0.2 Hz / 40 deg.
guidance: {cruise_speed: 25 ft/s}
run: {duration: 100 s}
