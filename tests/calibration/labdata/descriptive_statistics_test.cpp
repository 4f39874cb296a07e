#include <catch2/catch.hpp>
#include <cmath>

#include "calibration/labdata/descriptive_statistics.hpp"

using namespace bpmcal::calib;

TEST_CASE("Descriptive statistics against hand values", "[labdata]") {
  const Summary s = summarize({4.0, 1.0, 3.0, 2.0});
  CHECK(s.n == 4);
  CHECK(s.mean == Approx(2.5));
  CHECK(s.sd == Approx(std::sqrt(5.0 / 3.0)));  // sum of squares 5, n - 1 = 3
  CHECK(s.median == Approx(2.5));
  // Type 7: h = (n - 1) p = 0.75 -> 1 + 0.75 (2 - 1) = 1.75; p = 0.9: h = 2.7 -> 3.7.
  CHECK(quantile_sorted({1, 2, 3, 4}, 0.25) == Approx(1.75));
  CHECK(quantile_sorted({1, 2, 3, 4}, 0.90) == Approx(3.7));
}

TEST_CASE("Correlation and log-log size-effect fit", "[labdata]") {
  std::vector<double> x, y, y2;
  for (int i = 1; i <= 20; ++i) {
    x.push_back(i);
    y.push_back(3.0 * std::pow(i, 2.0));
    y2.push_back(-std::exp(0.3 * i));
  }
  const PowerLawFit f = fit_power_law(x, y);
  CHECK(f.exponent == Approx(2.0).epsilon(1e-12));
  CHECK(f.prefactor == Approx(3.0).epsilon(1e-12));
  CHECK(f.r_squared == Approx(1.0).epsilon(1e-12));
  // Monotone decreasing but not linear: Spearman exactly -1, Pearson above -1.
  const Correlation c = correlate(x, y2);
  CHECK(c.spearman == Approx(-1.0).epsilon(1e-12));
  CHECK(c.pearson > -0.99);
  CHECK(correlate(x, x).pearson == Approx(1.0));
}
