# Thesis Fig. 45: vertical climb 50 ft -> 200 ft, 10 ft/s^2 maximum acceleration, 50 ft/s
# maximum speed, nominal power. Columns ctrl_p_rm_z_m (reference), ctrl_a_rm/pd/ad/h_z_mps2 and
# ctrl_err_outer_m show that the vehicle follows the reference model.
extends: controller_base.yaml
name: controller_fig45_climb
description: Height command 50 -> 200 ft, 10 ft/s^2, 50 ft/s, nominal power.
vehicle:
  controller:
    max_accel_vertical: 10 ft/s^2
    max_climb_rate: 50 ft/s
guidance: {cruise_speed: 50 ft/s, max_climb_rate: 50 ft/s, max_accel: 10 ft/s^2}
mission: {start: [0 ft, 0 ft, 50 ft], waypoints: [[0 ft, 0 ft, 200 ft]]}
run: {duration: 40 s}
