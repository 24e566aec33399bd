# LIDAR range on benchmark case 3 (the wall) flown by INTOPTOA, 100-300 ft.
# Both keys (sensors.lidar.max_range, guidance.plugin: builtin:intoptoa) are accepted since
# commit e845adc. INTOPTOA runs take many seconds each.
name: case3_sensor_range
base: base.yaml
set: [guidance.plugin=builtin:intoptoa]
parameters:
  - key: sensors.lidar.max_range
    range: {start: 100 ft, stop: 300 ft, step: 50 ft}
