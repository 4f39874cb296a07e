// The best-known combination of two correlated estimates, against the variance of a linear
// combination computed term by term.
#include <catch2/catch.hpp>
#include <cmath>

#include "calibration/calibrate/parameter_ridge.hpp"

using namespace bpmcal::calib;

TEST_CASE("parameter ridge: the product of powers the data fix, and how well") {
  // A bond strength known to 20 %, a radius multiplier to 10 %, correlated -0.95 (a stronger
  // bond with a thinner one gives the same critical force).
  const std::vector<double> v = {2.0e8, 0.8};
  const std::vector<double> se = {0.2 * 2.0e8, 0.1 * 0.8};
  const std::vector<std::vector<double>> r = {{1.0, -0.95}, {-0.95, 1.0}};
  const auto g = parameter_ridges(v, se, r);
  REQUIRE(g.size() == 1);
  CHECK(g[0].a == 0);  // the worse-known one carries the exponent's partner
  CHECK(g[0].b == 1);
  CHECK(g[0].exponent == Approx(1.9));
  CHECK(g[0].value == Approx(2.0e8 * std::pow(0.8, 1.9)));
  // var(x + e y) = s_a^2 + e^2 s_b^2 + 2 e r s_a s_b, term by term.
  const double var = 0.04 + 1.9 * 1.9 * 0.01 + 2.0 * 1.9 * (-0.95) * 0.2 * 0.1;
  CHECK(g[0].relative_se == Approx(std::sqrt(var)));
  CHECK(g[0].relative_se == Approx(0.2 * std::sqrt(1.0 - 0.95 * 0.95)));
  // It is the least: a little either side of e gives more.
  for (double de : {-0.1, 0.1}) {
    const double e = 1.9 + de;
    CHECK(0.04 + e * e * 0.01 + 2.0 * e * (-0.95) * 0.02 > var);
  }
}

TEST_CASE("parameter ridge: positive correlation gives a ratio; weak correlation or a zero value none") {
  const std::vector<double> v = {3.0e10, 1.5e8, 0.0};
  const std::vector<double> se = {0.3 * 3.0e10, 0.05 * 1.5e8, 0.1};
  // Shear modulus and bond strength both raise the strength: positively correlated estimates.
  const std::vector<std::vector<double>> r = {{1.0, 0.96, 0.99}, {0.96, 1.0, 0.5}, {0.99, 0.5, 1.0}};
  const auto g = parameter_ridges(v, se, r);
  REQUIRE(g.size() == 1);  // (0,2): the third value is 0, no logarithm; (1,2) below 0.9
  CHECK(g[0].a == 0);
  CHECK(g[0].b == 1);
  CHECK(g[0].exponent == Approx(-0.96 * 0.3 / 0.05));
  CHECK(g[0].relative_se == Approx(0.3 * std::sqrt(1.0 - 0.96 * 0.96)));
  CHECK(parameter_ridges(v, se, r, 0.97).empty());
  // A shear modulus known only to 30 %: past a limit of 25 % no first-order combination is given.
  CHECK(parameter_ridges(v, se, r, 0.9, 0.25).empty());
}
