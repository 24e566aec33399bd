# Fig. 35-40 (thesis §3.3.3): vertical avoidance flown over trees; here the McKenna test of
# Fig. 39-40: "over a group of small trees about 25 ft in height with a clearance of 50 ft. The
# horizontal speed was chosen as 10 ft/s." Closed loop with the RMAX model, the adaptive
# controller and the LIDAR (tf_common.yaml for the common choices).
# Ours: a row of seven trees of 22-28 ft (crown radius 10-12 ft) across and along the path
# between 300 and 480 ft, flat ground, level flight at 60 ft (the course's minimum altitude,
# reproduction.md §6) to (900 ft, 0, 60 ft); clearance 50 ft (so the command rises to ~75 ft over
# the trees); a 200 ft LIDAR range (the nominal range) with the trees seen only from 100 ft
# (`faults.class_max_range`: the thesis's sensor "detected the height of the middle of the tree
# at a distance of about 100 ft", §3.3.3), range 200 ft and horizon_min 100 ft in the optimiser.
extends: tf_common.yaml
scene:
  name: tf_tree_row
  description: Seven trees of 22-28 ft between 300 and 480 ft on flat ground.
  ground: {height: 0 m}
  objects:
    - {name: t1, shape: tree, base: [300 ft, 5 ft, 0 ft], height: 24 ft, crown_radius: 10 ft, trunk_radius: 0.8 ft}
    - {name: t2, shape: tree, base: [330 ft, -8 ft, 0 ft], height: 27 ft, crown_radius: 12 ft, trunk_radius: 0.8 ft}
    - {name: t3, shape: tree, base: [360 ft, 3 ft, 0 ft], height: 22 ft, crown_radius: 10 ft, trunk_radius: 0.8 ft}
    - {name: t4, shape: tree, base: [390 ft, -2 ft, 0 ft], height: 28 ft, crown_radius: 12 ft, trunk_radius: 0.8 ft}
    - {name: t5, shape: tree, base: [420 ft, 6 ft, 0 ft], height: 25 ft, crown_radius: 11 ft, trunk_radius: 0.8 ft}
    - {name: t6, shape: tree, base: [450 ft, -5 ft, 0 ft], height: 23 ft, crown_radius: 10 ft, trunk_radius: 0.8 ft}
    - {name: t7, shape: tree, base: [480 ft, 1 ft, 0 ft], height: 26 ft, crown_radius: 11 ft, trunk_radius: 0.8 ft}
mission:
  start: [0 ft, 0 ft, 60 ft]
  waypoints: [[900 ft, 0 ft, 60 ft]]
  arrival_tolerance: 10 ft
  arrival_speed: 3 ft/s
run:
  clearance: {horizontal: 50 ft, vertical: 50 ft}
sensors:
  lidar:
    max_range: 200 ft
    faults: {class_max_range: {tree_crown: 100 ft, tree_trunk: 100 ft}}
guidance:
  intoptoa:
    terrain_following:
      base: {cruise_speed: 10 ft/s}
      clearance: 50 ft
      z_min: 50 ft
      range: 200 ft
      horizon_min: 100 ft
