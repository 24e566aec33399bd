# Fig. 31: terrain following at 10 ft/s, closed loop (tf_base.yaml).
extends: tf_base.yaml
guidance:
  intoptoa:
    terrain_following:
      base: {cruise_speed: 10 ft/s}
