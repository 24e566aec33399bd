# Fig. 47 (thesis §4.3.3): the scenario of Fig. 42 (climb_limit.yaml: same block, power, flight)
# with the climb-rate limit detection logic ON (guidance/intoptoa/climb_limit.h, thesis Fig. 44:
# second-order command shaping, composite error, first-order filter tau = 0.1 s, threshold
# 15 ft/s^2; the other detector keys are the module's defaults, not fitted to this run).
extends: climb_limit.yaml
guidance:
  intoptoa:
    climb_limit: {enabled: true}
