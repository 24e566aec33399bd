# Thesis Fig. 46: the Fig. 45 climb with reduced available power. The thesis used 60 % of the
# nominal power; this RMAX-class model needs 61.9 % of the rated power just to hover
# (docs/vehicle.md), so 60 % would descend. 70 % gives a steady vertical climb limit of 8.0 ft/s
# and is used here; `--set vehicle.engine.available_power_fraction=0.6` flies the thesis value
# (the hedged reference then descends with the vehicle). ctrl_power_limited = 1 while the power
# bound on the effective collective is active.
extends: controller_fig45_climb.yaml
name: controller_fig46_reduced_power
description: Fig. 45 climb at 70 % available power; the hedge slows the reference model.
vehicle:
  engine: {available_power_fraction: 0.70}
run: {duration: 50 s}
