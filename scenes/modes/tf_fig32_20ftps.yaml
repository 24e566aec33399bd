# Fig. 32: terrain following at 20 ft/s, closed loop (tf_base.yaml).
extends: tf_base.yaml
guidance:
  intoptoa:
    terrain_following:
      base: {cruise_speed: 20 ft/s}
