# Benchmark case 4 flown by the full stack (RMAX, adaptive controller, LIDAR, grid, cuboids,
# global path, INTOPTOA): bench.yaml's settings over the scene case4.yaml.
extends: bench.yaml
scene: case4.yaml
