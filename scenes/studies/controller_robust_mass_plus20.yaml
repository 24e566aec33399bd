extends: controller_robust_base.yaml
name: controller_robust_mass_plus20
description: Robustness course, flown mass +20 % (240 lb), controller designed for 200 lb.
vehicle:
  mass_properties: {mass: 240 lb}
