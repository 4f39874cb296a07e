#pragma once
// A seeded random source whose every transform is written out here, so that the same seed gives
// bit-identical numbers on every platform with IEEE doubles (std::*_distribution leaves its
// algorithm to the library). The engine is std::mt19937_64, whose output the standard fixes.
#include <Eigen/Dense>
#include <cstdint>
#include <random>

namespace bpmcal::engine {

// SplitMix64 (Steele, Lea & Flood 2014): the finaliser that turns counters into decorrelated
// 64-bit seeds, so that independent streams (per test, per rock, per purpose) can be derived
// from one seed. splitmix64 advances by the golden-ratio increment first, as the generator does.
constexpr std::uint64_t splitmix64_mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
constexpr std::uint64_t kSplitMix64Gamma = 0x9E3779B97F4A7C15ull;
constexpr std::uint64_t splitmix64(std::uint64_t x) { return splitmix64_mix(x + kSplitMix64Gamma); }

class Rng {
public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  std::uint64_t next_u64() { return engine_(); }

  // Uniform in [0, 1): the top 53 bits of one draw, times 2^-53.
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform in (0, 1): never 0, so that log() is finite.
  double uniform_open01() { return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  // Uniform integer in [0, n) by Lemire's multiply-shift with rejection (exactly uniform).
  std::uint64_t index(std::uint64_t n);

  // Standard normal by Marsaglia's polar method (uses only log and sqrt); the second value of
  // each pair is kept for the next call.
  double normal();
  // Normal(mean, sd) truncated to [lo, hi] (a "capped" normal), by rejection. sd > 0, lo < hi.
  double truncated_normal(double mean, double sd, double lo, double hi);
  // Uniform on the unit sphere (normalised normal triple).
  Eigen::Vector3d unit_vector();

private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace bpmcal::engine
