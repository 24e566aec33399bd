// Seeded pseudo-random numbers that give the same sequence on every platform and standard
// library (std::normal_distribution does not). xoshiro256** seeded through SplitMix64.
#pragma once

#include <cstdint>
#include <string_view>

namespace ofn::core {

/// A small, copyable generator. Every random process in ofnsim owns one, seeded from the run
/// seed and a stream name (`Rng(seed, "lidar.noise")`), so adding a process never shifts another.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0, std::string_view stream = "");
  std::uint64_t next_u64();
  /// Uniform in [0, 1).
  double uniform();
  /// Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// Standard normal (Marsaglia polar method, cached pair).
  double normal();
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  /// True with probability p.
  bool bernoulli(double p) { return uniform() < p; }

 private:
  std::uint64_t s_[4];
  double cached_ = 0.0;
  bool has_cached_ = false;
};

}  // namespace ofn::core
