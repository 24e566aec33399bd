extends: controller_robust_base.yaml
name: controller_robust_drag_x2
description: Robustness course, fuselage drag areas doubled.
vehicle:
  fuselage: {drag_area: [1.20 m^2, 3.20 m^2, 1.10 m^2]}
