# Fig. 34 flown closed loop: terrain following at 20 ft/s when the sensor is saturated (the top of
# the obstacle is not seen): the thesis's solution slows down to nearly zero, climbs, resumes.
# As scenes/studies/study_fig34_saturation.yaml (ours): a 200 ft building 100 ft deep (500-600 ft),
# the scanner's top beam 5 deg above the horizontal (field of view -60...+5 deg), from 20 ft.
# The contour is what the beams hit, which rises as the vehicle climbs and closes in; a return of a
# beam 3 deg or more above the horizontal (world frame; the top beam is at 5 deg in the body
# frame, the vehicle pitches) is taken as saturated and raised by 100 ft (ours; with 50 ft, as
# in the study, the closed loop hit the face, measured, and without the margin too).
extends: tf_common.yaml
scene:
  name: tf_saturation
  description: One 200 ft building, 100 ft deep, face at 500 ft, on flat ground.
  ground: {height: 0 m}
  objects:
    - {name: building, shape: box, class: building, base: [550 ft, 0 ft, 0 ft], size: [100 ft, 200 ft, 200 ft]}
mission:
  start: [0 ft, 0 ft, 20 ft]
  waypoints: [[900 ft, 0 ft, 40 ft]]
  arrival_tolerance: 10 ft
  arrival_speed: 3 ft/s
sensors:
  lidar: {max_range: 300 ft, fov: 65 deg, center_angle: -27.5 deg}
guidance:
  intoptoa:
    terrain_following:
      saturation_elevation: 3 deg
      saturation_margin: 100 ft
