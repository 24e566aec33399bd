# Fig. 64 with a 0.1 s solve latency (1 guidance step at 10 Hz, the kernel default); latency_level.yaml.
extends: latency_level.yaml
guidance:
  intoptoa: {latency_steps: 1}
