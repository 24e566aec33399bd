extends: controller_robust_base.yaml
name: controller_robust_cg_offset
description: Robustness course, c.g. 5 cm forward and 2 cm left of the design position.
vehicle:
  cg_offset: [0.05 m, 0.02 m, 0 m]
