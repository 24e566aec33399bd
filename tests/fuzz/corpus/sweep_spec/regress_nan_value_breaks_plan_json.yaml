base: base.yaml
parameters:
  - key: guidance.plugin
    values: [builtin:waypoints, [guidance.plugxin, {key: builtin:waypoints, values: [10 %, a "quoted" \ value, a "quoted" \ value, ~, "", "#x"]}, village_speed, ~, {key: vehicle.tau.0, uniform: [0.4 s]}, 10, {nav: {extends: {height: {file: {radius: {scale: {rates: {rates: {parameters: {name: {choice: {terrain: {duration: {count: {terrain: {model: {normal: {vehicle: {lidar: {objects: {objects: {radius: {guidance: {height: {integer: {classes: {uniform: {set: {start: {normal: x=1}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}], village_speed, ~, ../.., nan m, a "quoted" \ value]
