# Command speed on the village course (thesis §6.5: 15 and 25 ft/s). Works now with the waypoint
# follower (no avoidance yet: expect collisions where the course meets the trees).
#   build/ofnsim sweep scripts/sweeps/village_speed.yaml --out sweep-village
name: village_speed
base: base.yaml
parameters:
  - key: guidance.cruise_speed
    unit: ft/s
    values: [10, 15, 20, 25]
