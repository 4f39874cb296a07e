#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "calibration/labdata/weibull_fit.hpp"

using namespace bpmcal::calib;

namespace {

// The test's own log-likelihood (not the library's), for the reference computations.
double loglik(const std::vector<double>& f, const std::vector<double>& c, double k, double s) {
  double l = 0;
  for (double x : f) l += std::log(k) - std::log(s) + (k - 1) * std::log(x / s) - std::pow(x / s, k);
  for (double x : c) l -= std::pow(x / s, k);
  return l;
}

// Deterministic "sample": Weibull quantiles at the mid-points (i - 0.5) / n.
std::vector<double> quantile_sample(int n, double k, double s) {
  std::vector<double> v;
  for (int i = 1; i <= n; ++i) v.push_back(s * std::pow(-std::log(1.0 - (i - 0.5) / n), 1.0 / k));
  return v;
}

// Reference MLE by brute force: a grid in (ln k, ln s), refined around the best point.
std::pair<double, double> brute_force_mle(const std::vector<double>& f, const std::vector<double>& c) {
  double lk = std::log(2.0), ls = std::log(10.0), span = 2.0;
  for (int level = 0; level < 40; ++level) {
    double best = -INFINITY, bk = lk, bs = ls;
    for (int i = -10; i <= 10; ++i)
      for (int j = -10; j <= 10; ++j) {
        const double a = lk + span * i / 10.0, b = ls + span * j / 10.0;
        const double l = loglik(f, c, std::exp(a), std::exp(b));
        if (l > best) {
          best = l;
          bk = a;
          bs = b;
        }
      }
    lk = bk;
    ls = bs;
    span *= 0.5;
  }
  return {std::exp(lk), std::exp(ls)};
}

}  // namespace

TEST_CASE("Weibull MLE: known shape gives the closed-form scale", "[labdata]") {
  const std::vector<double> f = {3.1, 7.4, 9.9, 12.0, 15.5}, c = {14.0, 20.0};
  // Exponential (k = 1): s = sum of all values / failures = (47.9 + 34) / 5.
  CHECK(weibull_scale_for_shape(f, c, 1.0) == Approx(81.9 / 5.0).epsilon(1e-14));
  // k = 2: s = sqrt(sum x^2 / r).
  double s2 = 0;
  for (double x : f) s2 += x * x;
  for (double x : c) s2 += x * x;
  CHECK(weibull_scale_for_shape(f, c, 2.0) == Approx(std::sqrt(s2 / 5.0)).epsilon(1e-14));
  // ... and it maximises the likelihood over s for that k (the test's own log L).
  const double s = weibull_scale_for_shape(f, c, 2.0);
  CHECK(loglik(f, c, 2.0, s) > loglik(f, c, 2.0, s * 1.001));
  CHECK(loglik(f, c, 2.0, s) > loglik(f, c, 2.0, s * 0.999));
}

TEST_CASE("Weibull MLE matches a brute-force reference, complete and censored", "[labdata]") {
  std::vector<double> f = quantile_sample(40, 2.5, 15.0), c;
  for (int censor = 0; censor < 2; ++censor) {
    if (censor) {  // the 6 strongest become lower bounds at 90 % of their value
      for (int i = 0; i < 6; ++i) {
        c.push_back(0.9 * f.back());
        f.pop_back();
      }
    }
    const WeibullFit w = fit_weibull(f, c);
    REQUIRE(w.ok);
    const auto [k, s] = brute_force_mle(f, c);
    CHECK(w.shape == Approx(k).epsilon(1e-6));
    CHECK(w.scale == Approx(s).epsilon(1e-6));
    // Score equations at the MLE (test's own derivative formulas).
    double dk = f.size() / w.shape, ds = -double(f.size()) * w.shape / w.scale;
    for (double x : f) dk += std::log(x / w.scale);
    for (const auto* v : {&f, &c})
      for (double x : *v) {
        const double z = std::pow(x / w.scale, w.shape);
        dk -= z * std::log(x / w.scale);
        ds += w.shape / w.scale * z;
      }
    CHECK(std::fabs(dk) < 1e-8);
    CHECK(std::fabs(ds * w.scale) < 1e-8);
  }
}

TEST_CASE("Weibull MLE: censoring shifts the scale up", "[labdata]") {
  std::vector<double> all = quantile_sample(30, 2.5, 15.0);
  std::vector<double> f(all.begin(), all.end() - 5), c(all.end() - 5, all.end());
  const WeibullFit as_failures = fit_weibull(all, {});
  const WeibullFit censored = fit_weibull(f, c);
  const WeibullFit dropped = fit_weibull(f, {});
  REQUIRE(as_failures.ok);
  REQUIRE(censored.ok);
  REQUIRE(dropped.ok);
  // A censored value only says "stronger than this": the fit must put more mass above it than
  // a failure there would, and dropping the strongest rocks biases the scale down most.
  CHECK(censored.scale > as_failures.scale);
  CHECK(as_failures.scale > dropped.scale);
}

TEST_CASE("Weibull confidence intervals: LR bounds sit at chi2/2, Wald from the observed information", "[labdata]") {
  const std::vector<double> f = quantile_sample(60, 2.5, 15.0), c = {30.0, 32.0};
  const WeibullFit w = fit_weibull(f, c, 0.95);
  REQUIRE(w.ok);
  const double half_chi2 = 0.5 * 1.959963984540054 * 1.959963984540054;  // chi2(1, 0.95) / 2 = 1.9207
  for (double kb : {w.shape_lr_lo, w.shape_lr_hi})
    CHECK(w.log_likelihood - loglik(f, c, kb, weibull_scale_for_shape(f, c, kb)) == Approx(half_chi2).epsilon(1e-6));
  CHECK(w.shape_lr_lo < w.shape);
  CHECK(w.shape < w.shape_lr_hi);
  CHECK(w.scale_lr_lo < w.scale);
  CHECK(w.scale < w.scale_lr_hi);
  // Observed information by central differences of the test's own log L.
  const double k = w.shape, s = w.scale, hk = 1e-4 * k, hs = 1e-4 * s;
  auto L = [&](double a, double b) { return loglik(f, c, a, b); };
  const double Hkk = (L(k + hk, s) - 2 * L(k, s) + L(k - hk, s)) / (hk * hk);
  const double Hss = (L(k, s + hs) - 2 * L(k, s) + L(k, s - hs)) / (hs * hs);
  const double Hks = (L(k + hk, s + hs) - L(k + hk, s - hs) - L(k - hk, s + hs) + L(k - hk, s - hs)) / (4 * hk * hs);
  const double det = Hkk * Hss - Hks * Hks;
  CHECK(w.shape_se == Approx(std::sqrt(-Hss / det)).epsilon(1e-4));
  CHECK(w.scale_se == Approx(std::sqrt(-Hkk / det)).epsilon(1e-4));
  // With 60 failures the two kinds of interval nearly agree.
  CHECK(w.shape_wald_lo == Approx(w.shape_lr_lo).epsilon(0.05));
  CHECK(w.shape_wald_hi == Approx(w.shape_lr_hi).epsilon(0.05));
}

TEST_CASE("Kolmogorov-Smirnov and Anderson-Darling against hand values", "[labdata]") {
  // Exponential (k = 1, s = 1) at x = -ln(1 - u) has F(x) = u exactly.
  const std::vector<double> x = {-std::log(0.8), -std::log(0.5), -std::log(0.1)};  // u = 0.2, 0.5, 0.9
  const GoodnessOfFit g = goodness_of_fit(x, 1.0, 1.0);
  // D = max(1/3 - 0.2, 0.2, 2/3 - 0.5, 0.5 - 1/3, 1 - 0.9, 0.9 - 2/3) = 0.9 - 2/3.
  CHECK(g.ks_D == Approx(0.9 - 2.0 / 3.0).epsilon(1e-12));
  // A2 = -3 - (1/3)[1 (ln .2 + ln .1) + 3 (ln .5 + ln .5) + 5 (ln .9 + ln .8)] = 0.2378088.
  CHECK(g.ad_A2 == Approx(0.23780880788).epsilon(1e-9));
  // Kolmogorov distribution: the classic 5 % point 1.3581 and 1 % point 1.6276.
  CHECK(kolmogorov_q(1.3581) == Approx(0.05).epsilon(1e-3));
  CHECK(kolmogorov_q(1.6276) == Approx(0.01).epsilon(2e-3));
  CHECK(normal_quantile(0.975) == Approx(1.959963984540054).epsilon(1e-12));
}

TEST_CASE("Weibull plot: Johnson's adjusted ranks and Bernard's median ranks", "[labdata]") {
  // n = 5 sorted: F 1, C 2, F 3, F 4, C 5. Ranks: 1; 1 + (6 - 1)/(1 + 3) = 2.25;
  // 2.25 + (6 - 2.25)/(1 + 2) = 3.5.
  const auto rows = weibull_plot({1.0, 3.0, 4.0}, {2.0, 5.0}, 2.0, 3.0);
  REQUIRE(rows.size() == 3);
  CHECK(rows[0].adjusted_rank == Approx(1.0));
  CHECK(rows[1].adjusted_rank == Approx(2.25));
  CHECK(rows[2].adjusted_rank == Approx(3.5));
  CHECK(rows[1].median_rank == Approx((2.25 - 0.3) / 5.4));
  CHECK(rows[2].y == Approx(std::log(-std::log(1.0 - (3.5 - 0.3) / 5.4))));
  CHECK(rows[2].fitted_y == Approx(2.0 * (std::log(4.0) - std::log(3.0))));
}
