extends: base.yaml
vehicle: {model: rmax}
sensors: {lidar: {}}
