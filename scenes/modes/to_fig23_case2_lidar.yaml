# Fig. 23 (case 2, horizontal avoidance) with the obstacle found by the LIDAR instead of given
# virtually: `source: perception` takes the first cuboid of the database (docs/perception.md)
# whose face is within 600 ft along the leg. Ours: a 700 ft LIDAR range with the controller's
# yaw oscillation on (the thesis's 0.2 Hz, 40 deg sweep, so the vertical scanner sees in 3-D), a
# 300-cell grid of 4 ft cells (1200 ft). The rest as to_fig20_case2.yaml.
extends: to_fig20_case2.yaml
vehicle:
  controller:
    yaw_oscillation: {enabled: true}
sensors:
  lidar: {max_range: 700 ft}
guidance:
  perception:
    grid: {cells: 300, cell_size: 4 ft}
  intoptoa:
    time_optimal:
      source: perception
      detection_range: 600 ft
