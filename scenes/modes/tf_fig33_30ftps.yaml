# Fig. 33: terrain following at 30 ft/s, closed loop (tf_base.yaml).
extends: tf_base.yaml
guidance:
  intoptoa:
    terrain_following:
      base: {cruise_speed: 30 ft/s}
