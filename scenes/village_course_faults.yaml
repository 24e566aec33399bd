# village_course.yaml with the LIDAR faults the thesis observed over the McKenna site (§6.5,
# §3.3.3; ../shared/docs/reproduction.md §6; the fault models in docs/sensors.md):
#  - trees seen only from ~100 ft: no return from tree crowns and trunks beyond 100 ft;
#  - false hits along the line of sight to the sun: the 25 ft/s flight's false hits lay along
#    the line to the sun near the secondary target (NE, on the east leg, flown northwards), so
#    the sun is put due north (azimuth 90 deg from x = east towards y = north), 20 deg up (a
#    January afternoon's low sun; inside the scan's +-55 deg view), every beam inside the
#    default 2 deg cone returning a false hit with probability 0.5.
# The values are a plausible stand-in, not measured: the thesis gives no rates.
extends: village_course.yaml
sensors:
  lidar:
    faults:
      class_max_range: {tree_crown: 100 ft, tree_trunk: 100 ft}
      sun_probability: 0.5
      sun_azimuth: 90 deg
      sun_elevation: 20 deg
