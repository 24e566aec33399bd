# Fig. 47 (thesis §4.3.3) by the thesis's mechanism: the scenario of Fig. 42
# (climb_limit_ch3.yaml: same block, power, flight and chapter-3 planner) with the climb-rate
# limit detection logic ON (thesis Fig. 44: the controller's vertical reference model without
# its hedge, the composite error of Eq. 83 with the controller's vertical PD gains, a first-order
# filter tau = 0.1 s, threshold 15 ft/s^2). When the detector lowers w_U by 1 ft/s below the
# flown plan's, the vertical avoidance is solved again from the command's state with the lowered
# limit (horizontal speed free in [0, 30 ft/s], Eq. 76; from the measured state), both directions
# (Fig. 11): the planner slows down and climbs what the vehicle can climb, or turns when that
# climb no longer fits before the block (measured: docs/studies.md).
extends: climb_limit_ch3.yaml
guidance:
  intoptoa:
    time_optimal:
      climb_limit: {enabled: true}
