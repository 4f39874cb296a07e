#include <catch2/catch.hpp>

#include <cmath>

#include "calibration/calibrate/calibration_targets.hpp"

using namespace bpmcal::calib;

TEST_CASE("Wasserstein-1 of shifted and of unequal-size samples matches the closed form") {
  // A shift by c moves every quantile by c: W1 = c.
  CHECK(wasserstein1({1, 2, 3, 4}, {3, 4, 5, 6}) == Approx(2.0).epsilon(1e-14));
  // {0, 1} against {0, 0, 1, 1}: identical empirical distributions.
  CHECK(wasserstein1({0, 1}, {0, 0, 1, 1}) == Approx(0.0).margin(1e-15));
  // {0} against {0, 1}: half the mass moves by 1.
  CHECK(wasserstein1({0}, {0, 1}) == Approx(0.5).epsilon(1e-14));
  // Uniform grids: {0, 1, 2} against {0, 3}: quantile functions differ by |0-0| on [0,1/3],
  // |1-0| on [1/3,1/2], |1-3| on [1/2,2/3], |2-3| on [2/3,1] -> 1/6 + 2/6 + 1/3 = 5/6.
  CHECK(wasserstein1({0, 1, 2}, {0, 3}) == Approx(5.0 / 6.0).epsilon(1e-14));
}

namespace {

std::vector<TestOutcome> outcomes(const std::vector<double>& strengths, const std::vector<double>& comp) {
  std::vector<TestOutcome> v;
  for (std::size_t i = 0; i < strengths.size(); ++i) {
    TestOutcome o;
    o.valid = true;
    o.broken = true;
    o.height_m = 0.025;
    o.strength_Pa = strengths[i];
    o.compression_at_break = comp[i];
    o.secant_stiffness_N_per_m = 1e7;
    v.push_back(o);
  }
  return v;
}

}  // namespace

TEST_CASE("targets of identical samples vanish and a scaled sample gives its relative error") {
  const std::vector<double> s = {8e6, 10e6, 12e6, 15e6, 9e6, 11e6, 14e6, 7e6};
  const std::vector<double> c = {0.03, 0.04, 0.05, 0.045, 0.035, 0.04, 0.05, 0.03};
  const StrengthSample m = sample_of(outcomes(s, c));
  const std::vector<TargetWeight> w = {{TargetKind::mean_strength, 1.0},
                                       {TargetKind::weibull_modulus, 1.0},
                                       {TargetKind::median_compression, 1.0},
                                       {TargetKind::strength_distance, 1.0}};
  const TargetEvaluation same = evaluate_targets(m, m, w);
  CHECK(same.objective == Approx(0.0).margin(1e-20));
  // Every strength x 1.1: mean +10 %, the Weibull modulus unchanged (a scale family), the
  // distance = 0.1 x measured mean / measured mean = 0.1; compression x 0.8: -20 %.
  std::vector<double> s2 = s, c2 = c;
  for (double& x : s2) x *= 1.1;
  for (double& x : c2) x *= 0.8;
  const TargetEvaluation e = evaluate_targets(m, sample_of(outcomes(s2, c2)), w);
  CHECK(e.rows[0].residual == Approx(0.1).epsilon(1e-9));
  CHECK(e.rows[1].residual == Approx(0.0).margin(1e-6));
  CHECK(e.rows[2].residual == Approx(-0.2).epsilon(1e-9));
  CHECK(e.rows[3].residual == Approx(0.1).epsilon(1e-9));
  CHECK(e.objective == Approx(0.01 + 0.04 + 0.01).epsilon(1e-6));
}

TEST_CASE("too few broken rocks make a target fail with the fixed penalty") {
  const std::vector<double> s = {8e6, 10e6, 12e6, 15e6, 9e6};
  const std::vector<double> c = {0.03, 0.04, 0.05, 0.045, 0.035};
  const StrengthSample m = sample_of(outcomes(s, c));
  auto sim = outcomes({9e6, 10e6}, {0.04, 0.04});
  const TargetEvaluation e = evaluate_targets(m, sample_of(sim), {{TargetKind::mean_strength, 2.0}});
  CHECK_FALSE(e.complete);
  CHECK(e.objective == Approx(2.0 * kFailedResidual * kFailedResidual));
}

TEST_CASE("unbroken virtual rocks enter the Weibull fit as censored values") {
  std::vector<TestOutcome> v = outcomes({8e6, 10e6, 12e6, 15e6, 9e6}, {0.03, 0.04, 0.05, 0.045, 0.035});
  TestOutcome u;
  u.valid = true;
  u.broken = false;
  u.strength_Pa = 20e6;
  v.push_back(u);
  const StrengthSample s = sample_of(v);
  CHECK(s.broken == 5);
  CHECK(s.censored == 1);
  CHECK(s.n == 6);
  CHECK(s.mean_strength == Approx(10.8e6));
  REQUIRE(s.weibull.ok);
  CHECK(s.weibull.censored == 1);
}

TEST_CASE("compression distance: a scaled sample gives the shift of its quantiles over the median") {
  const std::vector<double> s = {8e6, 10e6, 12e6, 15e6, 9e6, 11e6, 14e6, 7e6};
  const std::vector<double> c = {0.03, 0.04, 0.05, 0.045, 0.035, 0.04, 0.05, 0.03};
  const StrengthSample m = sample_of(outcomes(s, c));
  const std::vector<TargetWeight> w = {{TargetKind::compression_distance, 2.0}};
  CHECK(evaluate_targets(m, m, w).rows[0].residual == Approx(0.0).margin(1e-15));
  // Every compression x 0.8 moves each quantile by 0.2 x itself: W1 = 0.2 x the mean (0.04),
  // divided by the measured median (0.04): 0.2 exactly.
  std::vector<double> c2 = c;
  for (double& x : c2) x *= 0.8;
  const TargetEvaluation e = evaluate_targets(m, sample_of(outcomes(s, c2)), w);
  REQUIRE(target_is_distance(TargetKind::compression_distance));
  CHECK(e.rows[0].measured == 0.0);
  CHECK(e.rows[0].residual == Approx(0.2).epsilon(1e-9));
  CHECK(e.objective == Approx(2.0 * 0.04).epsilon(1e-9));
  // Two humps against one: the median of {0.02 x4, 0.08 x4} is 0.05 either way, yet the
  // distance sees the split (each half moved by 0.03 from 0.05: W1 = 0.03, over 0.05).
  const StrengthSample one = sample_of(outcomes(s, std::vector<double>(8, 0.05)));
  const StrengthSample two = sample_of(outcomes(s, {0.02, 0.02, 0.02, 0.02, 0.08, 0.08, 0.08, 0.08}));
  CHECK(evaluate_targets(one, two, w).rows[0].residual == Approx(0.6).epsilon(1e-9));
  CHECK(evaluate_targets(one, two, {{TargetKind::median_compression, 1.0}}).rows[0].residual ==
        Approx(0.0).margin(1e-12));
}

namespace {

// The sample of n values at the mid-quantiles (k + 0.5) / n of a distribution with quantile
// function q: sorted, and as regular as a sample can be, so that order-statistic estimates
// meet their asymptotic values.
template <class Q>
std::vector<double> quantile_sample(int n, Q q) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) x[static_cast<std::size_t>(k)] = q((k + 0.5) / n);
  return x;
}

}  // namespace

TEST_CASE("median standard error from order statistics meets 1 / (2 f(m) sqrt(n))") {
  const int n = 1001;
  // Uniform on [0, 4]: f(m) = 1/4, so the median's asymptotic standard error is 2 / sqrt(n);
  // normal theory, sqrt(pi / 2) sd / sqrt(n) with sd = 4 / sqrt(12), gives 1.447 / sqrt(n).
  const auto uni = quantile_sample(n, [](double p) { return 4.0 * p; });
  CHECK(median_standard_error(uni) == Approx(2.0 / std::sqrt(n)).epsilon(0.02));

  // Two humps with a thin bridge: 0.45 on [2, 4], 0.1 on [4, 8], 0.45 on [8, 10]. The median
  // (6) lies on the bridge, f(m) = 0.1 / 4 = 0.025: standard error 20 / sqrt(n), far above the
  // normal-theory value of the same sample (its sd is about 2.9).
  const auto humps = quantile_sample(n, [](double p) {
    if (p < 0.45) return 2.0 + 2.0 * p / 0.45;
    if (p < 0.55) return 4.0 + 4.0 * (p - 0.45) / 0.1;
    return 8.0 + 2.0 * (p - 0.55) / 0.45;
  });
  const double se = median_standard_error(humps);
  CHECK(se == Approx(20.0 / std::sqrt(n)).epsilon(0.02));
  double mean = 0.0, ss = 0.0;
  for (double x : humps) mean += x / n;
  for (double x : humps) ss += (x - mean) * (x - mean);
  const double normal_theory = 1.2533 * std::sqrt(ss / (n - 1)) / std::sqrt(n);
  CHECK(se > 4.0 * normal_theory);

  // Too few values: no estimate.
  CHECK(std::isnan(median_standard_error({1, 2, 3, 4})));
}
