// Per-bond strength distributions: sample moments against the closed forms, and reproducibility.
#include "engine/bond_formation.hpp"
#include "engine/bond_strength_distribution.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

using namespace bpmcal::engine;

namespace {

struct Moments {
  double mean, var, min, max;
};

Moments moments(const std::vector<double>& x) {
  double m = 0.0;
  for (double v : x) m += v;
  m /= static_cast<double>(x.size());
  double s2 = 0.0;
  for (double v : x) s2 += (v - m) * (v - m);
  s2 /= static_cast<double>(x.size() - 1);
  return {m, s2, *std::min_element(x.begin(), x.end()), *std::max_element(x.begin(), x.end())};
}

// Sample mean within 5 standard errors, sample variance within 5% (n = 200000: the standard
// error of the variance is below 1% for these shapes).
void check_against_closed_form(const StrengthDistribution& d, std::uint64_t seed) {
  const std::size_t n = 200000;
  const Moments m = moments(sample_many(d, n, seed));
  const double mu = distribution_mean(d), var = distribution_variance(d);
  CHECK(std::abs(m.mean - mu) < 5.0 * std::sqrt(var / n));
  CHECK(m.var == Approx(var).epsilon(0.05));
}

}  // namespace

TEST_CASE("strength distribution: constant gives the value, no randomness", "[bond_strength]") {
  const auto x = sample_many(StrengthDistribution::constant_value(36e6), 100, 5);
  CHECK(std::all_of(x.begin(), x.end(), [](double v) { return v == 36e6; }));
}

TEST_CASE("strength distribution: uniform range moments and bounds", "[bond_strength]") {
  const auto d = StrengthDistribution::uniform_range(20e6, 50e6);
  check_against_closed_form(d, 1);
  CHECK(distribution_mean(d) == Approx(35e6));
  CHECK(distribution_variance(d) == Approx(30e6 * 30e6 / 12.0));
  const Moments m = moments(sample_many(d, 10000, 2));
  CHECK(m.min >= 20e6);
  CHECK(m.max < 50e6);
}

TEST_CASE("strength distribution: truncated normal moments and bounds", "[bond_strength]") {
  // Asymmetric cut: mean and variance differ from the parent's (closed form of the truncated
  // normal, e.g. Johnson, Kotz & Balakrishnan 1994, ch. 13).
  const auto d = StrengthDistribution::normal_truncated(36e6, 8e6, 30e6, 60e6);
  check_against_closed_form(d, 3);
  CHECK(distribution_mean(d) > 36e6);
  CHECK(distribution_variance(d) < 8e6 * 8e6);
  const Moments m = moments(sample_many(d, 10000, 4));
  CHECK(m.min >= 30e6);
  CHECK(m.max <= 60e6);
  // a symmetric wide cut is the parent normal
  const auto wide = StrengthDistribution::normal_truncated(36e6, 2e6, 16e6, 56e6);
  CHECK(distribution_mean(wide) == Approx(36e6));
  CHECK(distribution_variance(wide) == Approx(4e12).epsilon(1e-9));
}

TEST_CASE("strength distribution: Weibull moments and CDF", "[bond_strength]") {
  for (const double modulus : {1.5, 3.0, 10.0}) {
    const auto d = StrengthDistribution::weibull_dist(modulus, 40e6);
    check_against_closed_form(d, 7);
    // the scale is the 63.2% quantile: P(S <= lambda) = 1 - 1/e
    const auto x = sample_many(d, 100000, 8);
    const double below = static_cast<double>(std::count_if(x.begin(), x.end(), [](double v) { return v <= 40e6; }));
    CHECK(below / 100000.0 == Approx(1.0 - std::exp(-1.0)).margin(0.005));
  }
}

TEST_CASE("strength distribution: same seed same draws, other seed other draws", "[bond_strength]") {
  const auto d = StrengthDistribution::weibull_dist(5.0, 36e6);
  CHECK(sample_many(d, 1000, 42) == sample_many(d, 1000, 42));
  CHECK(sample_many(d, 1000, 42) != sample_many(d, 1000, 43));
  // the raw 64-bit stream is the standard's fixed mt19937_64 sequence (its 10000th output is
  // specified in [rand.predef]), so the uniform draws are the same everywhere
  std::mt19937_64 rng(5489u);
  rng.discard(9999);
  CHECK(rng() == 9981545732273789042ull);
}

TEST_CASE("strength distribution: validation names the field", "[bond_strength]") {
  CHECK(validate(StrengthDistribution::uniform_range(5e6, 1e6)).find("high") == 0);
  CHECK(validate(StrengthDistribution::weibull_dist(0.0, 1e6)).find("modulus") == 0);
  CHECK(validate(StrengthDistribution::normal_truncated(36e6, -1.0, 0, 1e8)).find("sd") == 0);
  // a window far in the tail cannot be sampled by rejection: refused
  CHECK(validate(StrengthDistribution::normal_truncated(36e6, 1e6, 80e6, 90e6)).find("mean") == 0);
  CHECK(validate(StrengthDistribution::constant_value(36e6)).empty());
}

TEST_CASE("bond formation: strengths drawn per bond, seeded, in bond order", "[bond_strength]") {
  Spheres s;
  for (int k = 0; k < 50; ++k) s.add(Vec3(2e-3 * k, 0, 0), 1e-3, 2630.0, 0, k);
  BondFormationParams p;
  p.sigma_c = StrengthDistribution::weibull_dist(8.0, 36e6);
  p.tau_c = StrengthDistribution::uniform_range(20e6, 28e6);
  p.seed = 99;
  const Bonds a = form_bonds(s, p), b = form_bonds(s, p);
  REQUIRE(a.size() == 49);
  CHECK(a.sigma_c == b.sigma_c);
  CHECK(a.tau_c == b.tau_c);
  CHECK(a.sigma_c == sample_many(p.sigma_c, 49, 99));
  p.seed = 100;
  CHECK(form_bonds(s, p).sigma_c != a.sigma_c);
  for (double t : a.tau_c) CHECK((t >= 20e6 && t < 28e6));
}
