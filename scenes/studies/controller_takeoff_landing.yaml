# Take-off from the ground (auto take-off to 3 m above the skids), hover hold, and a landing
# triggered by a timed event.
extends: controller_base.yaml
name: controller_takeoff_landing
description: Take-off, hover hold and landing of the RMAX model.
mission: {start: [0 m, 0 m, 0 m], start_on_ground: true, waypoints: [[0 m, 0 m, 3.6 m]]}
events:
  - {t: 20 s, set: {vehicle.hover: 1}}
  - {t: 25 s, set: {vehicle.land: 1}}
run: {duration: 40 s}
