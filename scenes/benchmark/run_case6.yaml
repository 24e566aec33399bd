# Benchmark case 6 flown by the full stack (RMAX, adaptive controller, LIDAR, grid, cuboids,
# global path, INTOPTOA): bench.yaml's settings over the scene case6.yaml.
extends: bench.yaml
scene: case6.yaml
