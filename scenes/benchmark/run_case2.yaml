# Benchmark case 2 flown by the full stack (RMAX, adaptive controller, LIDAR, grid, cuboids,
# global path, INTOPTOA): bench.yaml's settings over the scene case2.yaml.
extends: bench.yaml
scene: case2.yaml
