# Benchmark case 1 flown by the full stack (RMAX, adaptive controller, LIDAR, grid, cuboids,
# global path, INTOPTOA): bench.yaml's settings over the scene case1.yaml.
extends: bench.yaml
scene: case1.yaml
