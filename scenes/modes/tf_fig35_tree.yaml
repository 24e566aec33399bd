# Fig. 35-38 (thesis §3.3.3, the second flight test of vertical avoidance): "after avoiding the
# primary target, a tree of 60 ft in height, the vehicle suddenly began to sink"; the sensor
# "detected the height of the middle of the tree at a distance of about 100 ft, which was half of
# the nominal range", and the command height shifted when the front of the tree was measured.
# Closed loop with the RMAX model, the adaptive controller and the LIDAR (tf_common.yaml).
# The thesis gives neither the speed nor the clearance of this test. Ours: the simulations'
# 20 ft clearance, 20 ft/s climb and 15 ft/s descent limits (Fig. 31-33), 10 ft/s (the slowest
# simulated speed, and the third test's); one tree of 60 ft (crown radius 15 ft) at 400 ft on
# flat ground; level flight at 30 ft, below the tree top, to (900 ft, 0, 30 ft); a 200 ft LIDAR
# range (the nominal range) with the tree seen only from 100 ft (`faults.class_max_range`), range
# 200 ft and horizon_min 100 ft in the optimiser, as tf_fig39_trees.yaml.
extends: tf_common.yaml
scene:
  name: tf_tree_60ft
  description: One tree of 60 ft at 400 ft on flat ground.
  ground: {height: 0 m}
  objects:
    - {name: tree, shape: tree, base: [400 ft, 0 ft, 0 ft], height: 60 ft, crown_radius: 15 ft, trunk_radius: 1.2 ft}
mission:
  start: [0 ft, 0 ft, 30 ft]
  waypoints: [[900 ft, 0 ft, 30 ft]]
  arrival_tolerance: 10 ft
  arrival_speed: 3 ft/s
sensors:
  lidar:
    max_range: 200 ft
    faults: {class_max_range: {tree_crown: 100 ft, tree_trunk: 100 ft}}
guidance:
  intoptoa:
    terrain_following:
      base: {cruise_speed: 10 ft/s}
      range: 200 ft
      horizon_min: 100 ft
