# Fig. 63: blocking (single-threaded) optimisation with a 1 s solve: the command is frozen
# while the solve is pending (10 guidance steps at 10 Hz); latency_level.yaml.
extends: latency_level.yaml
guidance:
  intoptoa: {latency_steps: 10, execution: blocking}
