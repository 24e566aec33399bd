# The closed course over the village flown by the full stack (issue 8 item 6; thesis §6.5, the
# McKenna MOUT site demonstration of January 2012): RMAX, adaptive controller, LIDAR, grid,
# cuboids, global path, INTOPTOA. The mission is the scene's course (start at its first
# waypoint, the four corners, back to the first: closed). scripts/village_course.sh flies it at
# 15 and 25 ft/s, LIDAR faults off and on, by --set over this file.
#
# The thesis's settings: 60 ft minimum altitude, 50 ft minimum distance to obstacles. Here:
#  - vertical: the horizon's clearance above the height surface is 60 ft. Over open ground
#    (grid height 0, terrain <= 6 ft) that is the 60 ft minimum altitude; over an obstacle it
#    is 60 ft above its top, which satisfies the 50 ft minimum distance.
#  - horizontal: the grid's safety boundary is the 50 ft distance plus the Eq. 88 filter's
#    8.75 ft (the same derivation as bench.yaml's 25 ft + 8.75 ft): 58.75 ft.
#  - run.clearance (the reported box) is 50 ft x 50 ft, so clearance_violation_s is the time
#    spent closer than the 50 ft minimum distance; min_clearance_m is reported as measured.
#  - speed: the course speed (default 15 ft/s here; the script sets 25 ft/s by --set) bounds u,
#    |v| and the horizontal speed, and is the global path's speed for its time costs; vertical
#    speed 5 ft/s and the acceleration ellipsoid (1.64 ft/s^2) as in the benchmark.
#  - LIDAR: the benchmark's 200 ft range; faults off here (the script turns them on).
scene: village.yaml
run:
  duration: 500 s
  rates: {guidance: 2}
  clearance: {horizontal: 50 ft, vertical: 50 ft}
sensors:
  lidar: {max_range: 200 ft}
guidance:
  plugin: builtin:intoptoa
  intoptoa:
    horizon:
      cost: tracking
      clearance: 60 ft
      u_min: 0 ft/s
      u_max: 15 ft/s
      v_min: -15 ft/s
      v_max: 15 ft/s
      w_min: -5 ft/s
      w_max: 5 ft/s
      speed_max_horizontal: 15 ft/s
      speed_max: 15.9 ft/s
      accel_max: [1.64 ft/s^2, 1.64 ft/s^2, 1.64 ft/s^2]
    waypoints: {sensor_range: 200 ft}
    climb_limit: {nominal_limit: 5 ft/s}
    path_speed: 15 ft/s
  perception:
    grid: {safety_margin: 58.75 ft}
    # False-return rejection (docs/perception.md): with the 58.75 ft safety boundary one false hit
    # is a 117 ft phantom obstacle. Neighbour range consistency needs no sun direction; on here
    # with the faults off too, so that both runs fly the same perception.
    returns: {consistency: true}
    global_path: {speed: 15 ft/s}
