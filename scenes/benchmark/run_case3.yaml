# Benchmark case 3 flown by the full stack (RMAX, adaptive controller, LIDAR, grid, cuboids,
# global path, INTOPTOA): bench.yaml's settings over the scene case3.yaml.
extends: bench.yaml
scene: case3.yaml
