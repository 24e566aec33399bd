# Fig. 26 (case 0, climb limit 20 ft/s) with the lag of Eq. 71 in the plan: Eq. 75 is imposed on
# the command a_c = a + tau da/dt (limit_command_accel) as well as on a, so the one-shot solve
# plans the climb the vehicle can follow with that response lag. tau = 0.15 s is the RMAX's own
# (measured: the flown vertical acceleration of to_fig26_case0_20ftps.yaml between 25 and 60 s is
# the commanded one through a first-order lag of 0.15 s, best fit, RMS 0.27 m/s^2; the thesis
# gives no value for Eq. 71). Everything else is to_fig26_case0_20ftps.yaml.
extends: to_fig26_case0_20ftps.yaml
scene:
  name: fig20_case0_20ftps_lag
guidance:
  intoptoa:
    time_optimal:
      limits: {lag_tau: 0.15 s, limit_command_accel: true}
