extends: controller_robust_base.yaml
name: controller_robust_delay
description: Robustness course, 80 ms extra transport delay between controller and actuators.
vehicle:
  actuator_delay: 80 ms
