// Missing runs filled by the main-effects model (Yates 1933): exact on additive responses, and
// the reason it matters for screening: a mean-filled run shifts every contrast and hides effects.
#include <catch2/catch.hpp>
#include <cmath>

#include "doe/design.hpp"
#include "doe/fractional_factorial.hpp"
#include "doe/lenth.hpp"
#include "doe/missing_runs.hpp"

using namespace bpmcal::doe;

namespace {

// The screening design of bpmcal's default spec: 2^(7-3) resolution IV, 16 runs.
Design screening_design(int center_points) {
  const FractionalChoice c = choose_fractional(7, 0, 4);
  Design d = fractional_factorial(7, c.generators);
  add_center_points(d, center_points);
  return d;
}

// Main effects (2 beta) of the 16 factorial runs, and the eight other contrasts (the two-factor
// interaction chains), all 15 as Lenth's method sees them.
std::vector<double> contrasts(const Design& d, const Eigen::VectorXd& y) {
  std::vector<Eigen::VectorXd> cols;
  auto add = [&](const Eigen::VectorXd& c) {
    for (const auto& e : cols)
      if (std::abs(std::abs(e.dot(c)) - c.squaredNorm()) < 1e-9) return;
    cols.push_back(c);
  };
  const Eigen::MatrixXd x = d.coded.topRows(16);
  for (int j = 0; j < 7; ++j) add(x.col(j));
  for (int a = 0; a < 7; ++a)
    for (int b = a + 1; b < 7; ++b) add(x.col(a).cwiseProduct(x.col(b)));
  std::vector<double> e;
  for (const auto& c : cols) e.push_back(c.dot(y.head(16)) / 8.0);
  return e;
}

}  // namespace

TEST_CASE("a missing run of an additive response is filled with its exact value", "[missing_runs]") {
  const Design d = screening_design(2);
  REQUIRE(d.runs() == 18);
  const double beta[7] = {2.0, -1.0, 0.5, 0.25, -0.75, 0.1, 1.5};
  const double curvature = 0.3;  // centre runs sit 0.3 above the plane through the corners
  Eigen::VectorXd truth(d.runs());
  for (int i = 0; i < d.runs(); ++i) {
    double v = 3.0;
    for (int j = 0; j < 7; ++j) v += beta[j] * d.coded(i, j);
    if (d.coded.row(i).cwiseAbs().maxCoeff() == 0.0) v += curvature;
    truth(i) = v;
  }
  Eigen::VectorXd y = truth;
  const double nan = std::nan("");
  y(4) = nan;
  y(11) = nan;
  y(17) = nan;  // a centre run
  const MissingRunFill f = fill_missing_runs(d, y);
  REQUIRE(f.from_model);
  REQUIRE(f.filled == std::vector<int>{4, 11, 17});
  for (int i = 0; i < d.runs(); ++i) CHECK(f.y(i) == Approx(truth(i)).margin(1e-12));
}

TEST_CASE("a mean-filled run hides a real effect from Lenth's method and a model-filled one does not",
          "[missing_runs]") {
  const Design d = screening_design(0);
  // Two real effects (A 1.0, B 0.4) and small deterministic departures from additivity (the
  // "noise" Lenth's PSE estimates), as a common-random-number simulation gives them.
  Eigen::VectorXd y(16);
  for (int i = 0; i < 16; ++i)
    y(i) = 1.0 * d.coded(i, 0) / 2 + 0.4 * d.coded(i, 1) / 2 + 0.04 * std::sin(3.0 * i + 1.0);
  // The run at A, B high is lost (say no rock broke: the strongest corner).
  int lost = -1;
  for (int i = 0; i < 16 && lost < 0; ++i)
    if (d.coded(i, 0) > 0 && d.coded(i, 1) > 0) lost = i;
  REQUIRE(lost >= 0);
  const double me_full = lenth(contrasts(d, y)).me;
  REQUIRE(std::abs(contrasts(d, y)[1]) > me_full);  // with every run, B is found

  Eigen::VectorXd missing = y;
  missing(lost) = std::nan("");
  const MissingRunFill model = fill_missing_runs(d, missing);
  REQUIRE(model.from_model);
  CHECK(model.y(lost) == Approx(y(lost)).margin(0.15));
  const auto e_model = contrasts(d, model.y);
  CHECK(std::abs(e_model[0]) > lenth(e_model).me);
  CHECK(std::abs(e_model[1]) > lenth(e_model).me);

  double mean = 0.0;
  for (int i = 0; i < 16; ++i)
    if (i != lost) mean += y(i) / 15.0;
  Eigen::VectorXd mean_filled = y;
  mean_filled(lost) = mean;
  const auto e_mean = contrasts(d, mean_filled);
  CHECK(std::abs(e_mean[1]) < lenth(e_mean).me);  // every contrast moved by (y - mean) / 8
}

TEST_CASE("too few observed runs for the main-effects model fall back to their mean", "[missing_runs]") {
  const Design d = screening_design(0);
  Eigen::VectorXd y = Eigen::VectorXd::Constant(16, std::nan(""));
  for (int i = 0; i < 8; ++i) y(i) = static_cast<double>(i);  // 8 observed: 8 columns, no residual
  const MissingRunFill f = fill_missing_runs(d, y);
  CHECK_FALSE(f.from_model);
  for (int i = 8; i < 16; ++i) CHECK(f.y(i) == Approx(3.5));
  Eigen::VectorXd none = Eigen::VectorXd::Constant(16, std::nan(""));
  CHECK_THROWS(fill_missing_runs(d, none));
}
