# Fig. 64 with a 1 s solve latency (10 guidance steps at 10 Hz); latency_level.yaml.
extends: latency_level.yaml
guidance:
  intoptoa: {latency_steps: 10}
