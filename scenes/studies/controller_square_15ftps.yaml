# Square waypoint course (100 m side) at 15 ft/s with the LIDAR yaw oscillation on (0.2 Hz,
# 40 deg sweep, thesis §7.3.4). Cross- and along-track errors from timeseries.csv.
extends: controller_base.yaml
name: controller_square_15ftps
description: 100 m square at 15 ft/s, yaw oscillation 0.2 Hz / 40 deg.
vehicle:
  controller:
    yaw_oscillation: {enabled: true, sweep: 40 deg, frequency: 0.2 Hz}
guidance: {cruise_speed: 15 ft/s, max_accel: 10 ft/s^2}
mission:
  start: [0 m, 0 m, 30 m]
  waypoints: [[100 m, 0 m, 30 m], [100 m, 100 m, 30 m], [0 m, 100 m, 30 m], [0 m, 0 m, 30 m]]
run: {duration: 150 s, stop_on_arrival: true}
