# Hover hold at 30 m in moderate Dryden turbulence (MIL-F-8785C low altitude: W20 = 30 kn).
extends: controller_base.yaml
name: controller_hover_turbulence
description: Hover hold in moderate Dryden turbulence (W20 = 30 kn).
vehicle:
  wind:
    turbulence: {enabled: true, wind_speed_20ft: 30 kn, altitude: 30 m, airspeed: 5 m/s}
run: {duration: 120 s}
