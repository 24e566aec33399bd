# The benchmark runs' common settings (issue 8; thesis §6.1, ../shared/docs/reproduction.md §1):
# every run_caseN.yaml is this file plus the case's scene. `ofnsim bench` runs them; each can
# also be run alone: `ofnsim run scenes/benchmark/run_case3.yaml --out DIR`.
#
# The benchmark's limits: horizontal speed 10 ft/s, vertical speed 5 ft/s, acceleration norm
# 1.64 ft/s^2, clearance box 25 ft horizontal x 19.8 ft vertical (run.clearance's defaults).
# They go into the receding-horizon problem as its bounds: u and the horizontal speed <= 10 ft/s,
# |w| <= 5 ft/s, the acceleration ellipsoid a sphere of 1.64 ft/s^2; the vertical clearance
# above the grid surface 19.8 ft.
#
# Horizontal clearance: the grid's safety boundary fills every cell within `safety_margin` of a
# LIDAR hit. The Eq. 88 averaging window (7 x 7 cells of 2.5 ft) then lowers the surface within
# (a + 1/2) cells = 8.75 ft (2.67 m) of the filled region's edge (measured in docs/perception.md:
# "thin walls"), so the boundary is the clearance box's 25 ft plus that width: 33.75 ft
# (10.29 m). Derived from the box and the filter, the same for every case; not tuned per case.
#
# Issue 19 (docs/benchmark.md, "INTOPTOA as the thesis built it"): replanning at 10 Hz with a
# fixed 0.1 s latency (latency_steps 1; a solve costs tens of ms: the thesis's asynchronous
# thread), each solve starting from the command trajectory's state (initial_state: command; from
# the nav state at 10 Hz the controller's tracking lag restarts with every solve and the RMAX
# flew at ~5 ft/s), the global path as the initial guess (the planner's default) and
# V_tL = 9 ft/s (Eq. 86). The settings before issue 19 are reachable:
# --set run.rates.guidance=2 --set guidance.intoptoa.initial_state=nav
# --set guidance.intoptoa.initial_guess=straight --set guidance.intoptoa.travel_speed_min=0
#
# The horizon's tracking weights and the three horizon options below were chosen by the sweep of
# docs/benchmark.md ("The weights sweep", `scripts/weights_sweep.py`: ten settings over the six
# cases and a 20-scene generated set, the same setting for every scene): R = [20, 20, 20] m
# (before [30, 10, 10] m), clearance points at the node midpoints, the last horizon ending on the
# goal's height, and a climb-out at half the 5 ft/s climb limit when a solve starts below the
# clearance. The settings before the sweep: --set guidance.intoptoa.horizon.cost_scale=[30,10,10]
# --set guidance.intoptoa.horizon.clearance_subdivisions=0
# --set guidance.intoptoa.horizon.terminal_z_at_goal=false
# --set guidance.intoptoa.horizon.clearance_recovery_rate=0
#
# The horizon's vertical clearance is the box's 19.8 ft (6.035 m) plus a tracking allowance of
# 0.13 m: the vehicle follows the command within 0.128 m vertically at the 95th percentile (|z -
# z_cmd| after 5 s over the six cases with the settings above, 0.131 m with
# clearance_subdivisions 2; docs/benchmark.md, "The tracking allowance"). A plan on the box's
# edge put the vehicle inside it by millimetres wherever the clearance was active. Without it:
# --set guidance.intoptoa.horizon.clearance=19.8ft
#
# The part of a face no beam has looked at yet is assumed to continue sideways, 16.875 ft past
# the safety boundary, at the seen part's height (grid.unseen_lateral_extent; docs/perception.md,
# docs/benchmark.md "The unseen side of a face"): the ±20° yaw sweep shows a wide face in parts,
# and the plans of the first seconds headed for the edge of what had been seen. Three values were
# flown over the six cases and the generated set (half the boundary's 33.75 ft, the boundary's
# width, and 66 ft, the tallest obstacle); 16.875 ft missed the fewest targets (the sweep's
# ranking). Without it: --set guidance.perception.grid.unseen_lateral_extent=0
#
# Each horizon's B-splines have 7 intervals (18 coefficients per output) instead of the thesis's 5
# (docs/benchmark.md, "The horizon's intervals"): with 5, a plan's acceleration is a cubic over
# pieces of 4-5 s at the start and every replan starts from the last one's, so the command took
# 2-3 s to reach the 1.64 ft/s^2 limit from hover. 5, 6, 7 and 8 were flown over the six cases and the
# generated set; 7 missed the fewest targets with the lowest worst ratio (the sweep's ranking).
# Solve times stayed about as they were (median 25-48 ms per case, 25-45 ms with 5). Without it:
# --set guidance.intoptoa.horizon.spline_intervals=5
# The climb-out starts from the start's climb rate and holds over the start's own surface only
# (docs/intoptoa.md, docs/benchmark.md "gen11_boxes: the climb-out from rest", session 36): from
# rest inside the safety boundary the bound rising from t = 0 made every solve infeasible, and a
# plan could carry its deficit onto the obstacle's plateau, into the clearance box. Flown over
# the six cases and the generated set before they went in (gen11_boxes 1.119 -> 1.061). Without:
# --set guidance.intoptoa.horizon.clearance_recovery_onset=false
# --set guidance.intoptoa.horizon.clearance_recovery_level=false
run:
  duration: 200 s
  rates: {guidance: 10}
sensors:
  lidar: {max_range: 200 ft}
guidance:
  plugin: builtin:intoptoa
  intoptoa:
    latency_steps: 1
    initial_state: command
    travel_speed_min: 9 ft/s
    horizon:
      spline_intervals: 7
      cost: tracking
      cost_scale: [20 m, 20 m, 20 m]
      clearance_subdivisions: 1
      terminal_z_at_goal: true
      clearance_recovery_rate: 2.5 ft/s
      clearance_recovery_onset: true
      clearance_recovery_level: true
      clearance: 20.23 ft  # 6.035 m + 0.13 m = 6.165 m
      u_min: 0 ft/s
      u_max: 10 ft/s
      v_min: -10 ft/s
      v_max: 10 ft/s
      w_min: -5 ft/s
      w_max: 5 ft/s
      speed_max_horizontal: 10 ft/s
      speed_max: 11.2 ft/s
      accel_max: [1.64 ft/s^2, 1.64 ft/s^2, 1.64 ft/s^2]
    waypoints: {sensor_range: 200 ft}
    climb_limit: {nominal_limit: 5 ft/s}
  perception:
    grid: {safety_margin: 33.75 ft, unseen_lateral_extent: 16.875 ft}
