extends: controller_robust_base.yaml
name: controller_robust_mass_minus20
description: Robustness course, flown mass -20 % (160 lb), controller designed for 200 lb.
vehicle:
  mass_properties: {mass: 160 lb}
