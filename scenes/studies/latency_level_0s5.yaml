# Fig. 64 with a 0.5 s solve latency (5 guidance steps at 10 Hz); latency_level.yaml.
extends: latency_level.yaml
guidance:
  intoptoa: {latency_steps: 5}
