# Benchmark case 5 flown by the full stack (RMAX, adaptive controller, LIDAR, grid, cuboids,
# global path, INTOPTOA): bench.yaml's settings over the scene case5.yaml.
extends: bench.yaml
scene: case5.yaml
