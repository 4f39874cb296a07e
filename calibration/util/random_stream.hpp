#pragma once
// Bit-reproducible random numbers: std::mt19937_64 is fully specified by the standard, the
// std::*_distribution algorithms are not, so the transformations are written out here.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace bpmcal::calib {

class RandomStream {
public:
  explicit RandomStream(std::uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1): the top 53 bits of one draw.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform in (0, 1]: safe under log().
  double uniform_open0() { return 1.0 - uniform(); }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  // Standard normal by the Box-Muller transform (one of the pair is used, so that the number
  // of engine draws per call is fixed and streams stay aligned when options change).
  double normal() {
    const double u1 = uniform_open0(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  double lognormal(double median, double sigma_ln) { return median * std::exp(sigma_ln * normal()); }
  // Two-parameter Weibull by inversion: F(x) = 1 - exp(-(x/scale)^shape).
  double weibull(double shape, double scale) { return scale * std::pow(-std::log(uniform_open0()), 1.0 / shape); }
  bool bernoulli(double p) { return uniform() < p; }
  std::uint64_t raw() { return engine_(); }

private:
  std::mt19937_64 engine_;
};

}  // namespace bpmcal::calib
