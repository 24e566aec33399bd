# A MOUT-site-like village for the closed-course demonstration (thesis §6.5: McKenna MOUT site,
# Fort Benning, January 2012; ../shared/docs/reproduction.md §6).
#
# Why this geometry: the thesis flew a closed course around the site at 15 and 25 ft/s with
# 60 ft minimum altitude and 50 ft minimum distance to obstacles; the primary avoidance target
# was a tree of about 50 ft on the south-west part of the course (about L 60 x W 60 x H 50 ft,
# §6.4), the secondary a group of trees under 30 ft on the north-east part. The real site's
# layout is not in the thesis, so this village is a plausible stand-in:
#  - a rectangular course 800 ft x 600 ft (x east, y north) flown at 70 ft: the terrain rises
#    at most 6 ft, so the course keeps >= 60 ft above the ground everywhere;
#  - the primary tree (50 ft, crown radius 30 ft) stands under the south leg near the SW
#    corner: at 70 ft the course is only 20 ft above it (< 50 ft), so it must be avoided;
#  - the secondary group (four trees of 22-28 ft) stands under and beside the east leg near
#    the NE corner: 42-48 ft below the course (< 50 ft), so it too must be avoided;
#  - inside the course: buildings of 16-40 ft along a street (two are gable houses from
#    meshes/gable_house.obj), an east-west road (class road, ignored by clearance), utility
#    poles with wires between them (classes pole and wire, for the sensor models), a water
#    tower and a few trees. None is within 150 ft of the course legs.
# Units: feet, like the thesis; stored in SI.
name: village
description: MOUT-like village with a closed course at 70 ft (60 ft min altitude, 50 ft min distance).
terrain:
  origin: [-500 ft, -400 ft]
  size: [1000 ft, 800 ft]
  samples: [6, 5]
  heights: [0 ft, 0.5 ft, 1 ft, 1.5 ft, 2 ft, 2.5 ft,
            0.5 ft, 1 ft, 1.5 ft, 2 ft, 2.5 ft, 3 ft,
            1 ft, 1 ft, 0 ft, 0 ft, 3 ft, 4 ft,
            1.5 ft, 2 ft, 1 ft, 1 ft, 4 ft, 5 ft,
            2 ft, 2.5 ft, 3 ft, 4 ft, 5 ft, 6 ft]
objects:
  # The road: a thin slab along y = 0 (class road is ground-like: clearance ignores it).
  - {name: main_road, shape: box, class: road, center: [0 ft, 0 ft, 0 ft], size: [900 ft, 25 ft, 1 ft]}
  # Buildings north of the road.
  - {name: b1_hall, shape: box, class: building, base: [-150 ft, 50 ft, 0 ft], size: [60 ft, 40 ft, 25 ft]}
  - {name: b2_block, shape: box, class: building, base: [-60 ft, 60 ft, 0 ft], size: [40 ft, 40 ft, 35 ft]}
  - {name: b3_house, shape: mesh, class: building, file: meshes/gable_house.obj,
     position: [40 ft, 50 ft, 0 ft], scale: [50 ft, 30 ft, 20 ft]}
  - {name: b4_tower, shape: box, class: building, base: [150 ft, 60 ft, 0 ft], size: [40 ft, 60 ft, 40 ft]}
  # Buildings south of the road.
  - {name: b5_store, shape: box, class: building, base: [-120 ft, -80 ft, 0 ft], size: [50 ft, 40 ft, 18 ft]}
  - {name: b6_house, shape: mesh, class: building, file: meshes/gable_house.obj,
     position: [0 ft, -90 ft, 0 ft], yaw_deg: 90, scale: [40 ft, 40 ft, 16 ft]}
  - {name: b7_barracks, shape: box, class: building, base: [120 ft, -80 ft, 0 ft], size: [60 ft, 30 ft, 30 ft], yaw_deg: 15}
  - {name: water_tower, shape: cylinder, class: building, base: [250 ft, 0 ft, 0 ft], radius: 8 ft, height: 60 ft}
  # Utility poles along the north side of the road, wires between them at 28 ft.
  - {name: pole_1, shape: cylinder, class: pole, base: [-300 ft, 20 ft, 0 ft], radius: 0.5 ft, height: 30 ft}
  - {name: pole_2, shape: cylinder, class: pole, base: [-100 ft, 20 ft, 0 ft], radius: 0.5 ft, height: 30 ft}
  - {name: pole_3, shape: cylinder, class: pole, base: [100 ft, 20 ft, 0 ft], radius: 0.5 ft, height: 30 ft}
  - {name: wire_12, shape: cylinder, class: wire, center: [-200 ft, 20 ft, 28 ft], radius: 0.02 ft, height: 200 ft, pitch_deg: 90}
  - {name: wire_23, shape: cylinder, class: wire, center: [0 ft, 20 ft, 28 ft], radius: 0.02 ft, height: 200 ft, pitch_deg: 90}
  # Primary target: the ~50 ft tree under the south leg near the SW corner.
  - {name: primary_tree, shape: tree, base: [-250 ft, -300 ft, 0 ft], height: 50 ft, crown_radius: 30 ft, trunk_radius: 1.5 ft}
  # Secondary target: a group of trees under 30 ft on the east leg near the NE corner.
  - {name: group_tree_1, shape: tree, base: [400 ft, 180 ft, 5 ft], height: 28 ft, crown_radius: 12 ft, trunk_radius: 0.8 ft}
  - {name: group_tree_2, shape: tree, base: [385 ft, 210 ft, 5 ft], height: 22 ft, crown_radius: 9 ft, trunk_radius: 0.6 ft}
  - {name: group_tree_3, shape: tree, base: [420 ft, 225 ft, 5 ft], height: 26 ft, crown_radius: 10 ft, trunk_radius: 0.7 ft}
  - {name: group_tree_4, shape: tree, base: [395 ft, 245 ft, 5 ft], height: 24 ft, crown_radius: 8 ft, trunk_radius: 0.6 ft}
  # Other trees inside the course, of several heights.
  - {name: tree_a, shape: tree, base: [-250 ft, -100 ft, 1 ft], height: 45 ft, crown_radius: 15 ft, trunk_radius: 1 ft}
  - {name: tree_b, shape: tree, base: [-200 ft, 150 ft, 2 ft], height: 35 ft, crown_radius: 12 ft, trunk_radius: 0.8 ft}
  - {name: tree_c, shape: tree, base: [230 ft, -150 ft, 2 ft], height: 30 ft, crown_radius: 10 ft, trunk_radius: 0.7 ft}
  - {name: tree_d, shape: tree, base: [60 ft, 150 ft, 2 ft], height: 20 ft, crown_radius: 7 ft, trunk_radius: 0.5 ft}
course:
  waypoints:
    - [-400 ft, -300 ft, 70 ft]
    - [400 ft, -300 ft, 70 ft]
    - [400 ft, 300 ft, 70 ft]
    - [-400 ft, 300 ft, 70 ft]
  closed: true
  min_altitude: 60 ft
  min_distance: 50 ft
  speeds: [15 ft/s, 25 ft/s]
