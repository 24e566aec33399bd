base: base.yaml
combine: zip
parameters:
  - key: mission.waypoints
    values: [[[100, 0, 10]], [[50, 0, 10], [100, 0, 10 ft]]]
  - key: scene.ground
    values: [{height: 0}, {height: "1 m"}]
