objects:
  - {name: a, shape: box, center: [0,0,0], size: [-1, 1, 1]}
