objects:
  - {name: m, shape: mesh, file: /dev/zero}
