# LIDAR range on benchmark case 3 (the wall) flown by INTOPTOA, 100-300 ft.
# WAITING for keys: sensors.lidar.max_range (the LIDAR in the scenario) and
# guidance.plugin: builtin:intoptoa (the plug-in registered in the app). Until then every run
# fails on bad input and runs.csv shows ofnsim's message for it.
name: case3_sensor_range
base: ../../scenes/benchmark/case3.yaml
set: [guidance.plugin=builtin:intoptoa]
parameters:
  - key: sensors.lidar.max_range
    range: {start: 100 ft, stop: 300 ft, step: 50 ft}
