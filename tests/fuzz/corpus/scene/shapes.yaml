name: shapes
ground: {height: 1 ft}
classes: [crate]
objects:
  - {name: b, shape: box, class: crate, base: [0, 0, 0], size: [1, 2, 3], yaw_deg: 30}
  - {name: s, shape: sphere, center: [5, 0, 2], radius: 1}
  - {name: c, shape: cylinder, base: [9, 0, 0], radius: 0.5, height: 4, pitch_deg: 10, roll_deg: 5}
  - {name: m, shape: mesh, file: meshes/gable_house.obj, position: [20, 0, 0], scale: [5, 3, 2], up: y}
