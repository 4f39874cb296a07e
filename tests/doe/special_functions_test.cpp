// Distribution functions against closed forms and printed tables.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "doe/special_functions.hpp"

using namespace bpmcal::doe;

TEST_CASE("incomplete beta matches its closed forms", "[special]") {
  for (double x : {0.01, 0.2, 0.5, 0.77, 0.99}) {
    for (double b : {0.5, 1.0, 3.0, 10.0}) CHECK(incomplete_beta(x, 1.0, b) == Approx(1.0 - std::pow(1.0 - x, b)).epsilon(1e-12));
    for (double a : {0.5, 2.0, 7.5}) CHECK(incomplete_beta(x, a, 1.0) == Approx(std::pow(x, a)).epsilon(1e-12));
    CHECK(incomplete_beta(x, 2.0, 2.0) == Approx(3 * x * x - 2 * x * x * x).epsilon(1e-12));  // I_x(2,2)
  }
  for (double a : {0.5, 1.0, 4.0, 50.0, 400.0}) CHECK(incomplete_beta(0.5, a, a) == Approx(0.5).epsilon(1e-12));
  CHECK(incomplete_beta(0.0, 2, 3) == 0.0);
  CHECK(incomplete_beta(1.0, 2, 3) == 1.0);
}

TEST_CASE("t distribution CDF has the closed forms for 1 and 2 degrees of freedom", "[special]") {
  for (double t : {-30.0, -2.5, -0.3, 0.0, 0.7, 4.0, 100.0}) {
    CHECK(t_cdf(t, 1) == Approx(0.5 + std::atan(t) / std::numbers::pi).epsilon(1e-12));      // Cauchy
    CHECK(t_cdf(t, 2) == Approx(0.5 + t / (2 * std::sqrt(2 + t * t))).epsilon(1e-12));
  }
}

TEST_CASE("t quantiles reproduce the printed table", "[special]") {
  // Montgomery, Design and Analysis of Experiments, 8th ed., Appendix Table IV (t_{alpha,v},
  // upper-tail alpha), printed to 3 decimals.
  struct Row { double alpha, v, t; };
  const Row rows[] = {{0.025, 1, 12.706}, {0.025, 5, 2.571}, {0.025, 10, 2.228}, {0.025, 20, 2.086},
                      {0.025, 30, 2.042}, {0.05, 10, 1.812},  {0.005, 20, 2.845}, {0.10, 3, 1.638},
                      {0.0005, 5, 6.869}, {0.005, 5, 4.032},  {0.001, 5, 5.893}, {0.25, 8, 0.706}};
  for (const auto& r : rows) {
    CAPTURE(r.alpha, r.v);
    CHECK(t_quantile(1.0 - r.alpha, r.v) == Approx(r.t).margin(6e-4));
    CHECK(t_quantile(r.alpha, r.v) == Approx(-r.t).margin(6e-4));
  }
  CHECK(t_two_sided_p(2.228, 10) == Approx(0.05).margin(2e-4));
}

TEST_CASE("F quantiles and tail probabilities reproduce the printed table", "[special]") {
  // Montgomery, Appendix Table V (F_{alpha, v1, v2}), printed to 2 decimals (4052 to units).
  struct Row { double alpha, v1, v2, f; };
  const Row rows[] = {{0.05, 1, 10, 4.96}, {0.05, 3, 20, 3.10}, {0.01, 2, 12, 6.93}, {0.05, 4, 30, 2.69},
                      {0.01, 5, 10, 5.64}, {0.05, 2, 4, 6.94},  {0.05, 1, 4, 7.71},  {0.05, 10, 10, 2.98},
                      {0.25, 1, 1, 5.83},  {0.10, 6, 12, 2.33}};
  for (const auto& r : rows) {
    CAPTURE(r.alpha, r.v1, r.v2);
    CHECK(f_quantile(1.0 - r.alpha, r.v1, r.v2) == Approx(r.f).margin(0.006));
    CHECK(f_sf(r.f, r.v1, r.v2) == Approx(r.alpha).epsilon(0.02));
    CHECK(f_cdf(r.f, r.v1, r.v2) + f_sf(r.f, r.v1, r.v2) == Approx(1.0).epsilon(1e-12));
  }
  CHECK(f_quantile(0.99, 1, 1) == Approx(4052).margin(1.0));
  // F(1, v) is the square of t(v): P(F >= t^2) = P(|T| >= t).
  CHECK(f_sf(2.5 * 2.5, 1, 7) == Approx(t_two_sided_p(2.5, 7)).epsilon(1e-12));
}

TEST_CASE("normal quantiles reproduce the printed table", "[special]") {
  CHECK(normal_quantile(0.975) == Approx(1.959964).margin(1e-6));
  CHECK(normal_quantile(0.95) == Approx(1.644854).margin(1e-6));
  CHECK(normal_quantile(0.995) == Approx(2.575829).margin(1e-6));
  CHECK(normal_quantile(0.001) == Approx(-3.090232).margin(1e-6));
  CHECK(normal_quantile(0.5) == Approx(0.0).margin(1e-15));
  for (double p : {1e-12, 0.01, 0.3, 0.8}) CHECK(normal_cdf(normal_quantile(p)) == Approx(p).epsilon(1e-10));
}
