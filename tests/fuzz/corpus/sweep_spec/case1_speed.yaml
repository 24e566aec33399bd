# Quick demonstration (works now, point mass, ~0.05 s a run): cruise speed and acceleration limit of the
# waypoint follower on benchmark case 1 (out and back, no obstacle), a full grid of 4 x 3 runs.
#   build/ofnsim sweep scripts/sweeps/case1_speed.yaml --out sweep-case1
#   scripts/plot_sweep.py sweep-case1 --x guidance.cruise_speed_mps --y time_to_goal_s \
#       --group guidance.max_accel_mps2
name: case1_speed
base: base.yaml
set: [vehicle.model=point_mass, run.record_wall_time=false]
combine: grid
parameters:
  - key: guidance.cruise_speed
    range: {start: 5 ft/s, stop: 20 ft/s, step: 5 ft/s}
  - key: guidance.max_accel
    values: [0.5 m/s^2, 1 m/s^2, 2 m/s^2]
