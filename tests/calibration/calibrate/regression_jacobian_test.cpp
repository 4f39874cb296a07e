// The plane through the evaluations near the result: exact slopes on exact planes, the central
// differences on their own stencil, the points it must leave out, and the scatter it reports
// against noise of a known size.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>

#include "calibration/calibrate/regression_jacobian.hpp"

using namespace bpmcal::calib;

namespace {

// Two targets: a relative one (log(1 + r) = 0.05 + 0.8 u0 - 0.3 u1) and a distance
// (d = 0.02 + 0.1 u0 + 0.4 u1), at coded point `coded` (free parameters: u0, u1 active, u2 not).
EvaluationResult point(const std::vector<double>& coded, double noise_rel = 0.0, double noise_dist = 0.0) {
  EvaluationResult e;
  e.coded = coded;
  const double u0 = coded[0], u1 = coded[1];
  TargetRow rel, dist;
  rel.residual = std::expm1(0.05 + 0.8 * u0 - 0.3 * u1 + noise_rel);
  rel.se = 0.04;
  dist.residual = 0.02 + 0.1 * u0 + 0.4 * u1 + noise_dist;
  dist.se = 0.03;
  e.targets.rows = {rel, dist};
  return e;
}

// A portable uniform on [0, 1) (the standard distributions differ between libraries).
struct Lcg {
  std::uint64_t s;
  double next() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) * (1.0 / 9007199254740992.0);
  }
};

}  // namespace

TEST_CASE("regression Jacobian: exact slopes of an exact plane, scaled to d(r / se)/du at the centre") {
  const std::vector<int> active = {0, 1};
  const std::vector<bool> distance = {false, true};
  const EvaluationResult c = point({0.1, -0.2, 0.0});
  std::vector<EvaluationResult> h = {c};
  Lcg g{7};
  for (int k = 0; k < 12; ++k) h.push_back(point({0.1 + 0.4 * (g.next() - 0.5), -0.2 + 0.4 * (g.next() - 0.5), 0.0}));
  // Left out: one far away, one of another model (the inactive u2 elsewhere), one whose
  // targets failed. Each would pull the plane off if it were used.
  EvaluationResult far = point({0.9, 0.9, 0.0});
  far.targets.rows[0].residual = 5.0;
  EvaluationResult other = point({0.1, -0.2, 1.0});
  other.targets.rows[1].residual = 3.0;
  EvaluationResult failed = point({0.12, -0.21, 0.0});
  failed.targets.rows[0].residual = std::nan("");
  h.push_back(far);
  h.push_back(other);
  h.push_back(failed);

  const RegressionJacobian j = regression_jacobian(h, c, active, distance, 0.3);
  REQUIRE(j.ok);
  CHECK(j.points == 13);
  // d r / du = (1 + r_c) d log(1 + r) / du; divided by the centre's standard error.
  const double one_rc = 1.0 + c.targets.rows[0].residual;
  CHECK(j.jac[0] == Approx(one_rc * 0.8 / 0.04).epsilon(1e-10));
  CHECK(j.jac[1] == Approx(one_rc * -0.3 / 0.04).epsilon(1e-10));
  CHECK(j.jac[2] == Approx(0.1 / 0.03).epsilon(1e-10));
  CHECK(j.jac[3] == Approx(0.4 / 0.03).epsilon(1e-10));
  CHECK(j.jitter == Approx(0.0).margin(1e-9));
}

TEST_CASE("regression Jacobian: on the central-difference stencil alone it is the central difference") {
  // A curved relative target: log(1 + r) = u0^3 + u1; the stencil's plane has the difference
  // quotient (f(u + h) - f(u - h)) / 2h as its slope, not the derivative 3 u0^2.
  const double h = 0.08, u0 = 0.3, u1 = 0.1;
  auto at = [](double a, double b) {
    EvaluationResult e;
    e.coded = {a, b};
    TargetRow r;
    r.residual = std::expm1(a * a * a + b);
    r.se = 0.05;
    e.targets.rows = {r};
    return e;
  };
  const EvaluationResult c = at(u0, u1);
  const std::vector<EvaluationResult> hist = {c, at(u0 + h, u1), at(u0 - h, u1), at(u0, u1 + h), at(u0, u1 - h)};
  const RegressionJacobian j = regression_jacobian(hist, c, {0, 1}, {false}, 0.3);
  REQUIRE(j.ok);
  const double one_rc = 1.0 + c.targets.rows[0].residual;
  const double cd0 = (std::pow(u0 + h, 3) - std::pow(u0 - h, 3)) / (2 * h);
  CHECK(j.jac[0] == Approx(one_rc * cd0 / 0.05).epsilon(1e-9));
  CHECK(j.jac[1] == Approx(one_rc * 1.0 / 0.05).epsilon(1e-9));
  CHECK(cd0 != Approx(3 * u0 * u0));  // (the difference quotient is not the derivative here)
}

TEST_CASE("regression Jacobian: the scatter it reports is the noise put in, in target standard errors") {
  // Noise of sd 0.5 standard errors on both targets, 400 points: the scatter comes out 0.5 within
  // a few per cent, and the slopes within a few of their standard errors.
  const std::vector<int> active = {0, 1};
  const EvaluationResult c = point({0.0, 0.0, 0.0});
  std::vector<EvaluationResult> h = {c};
  Lcg g{2012};
  constexpr double kPi = 3.14159265358979323846;
  for (int k = 0; k < 400; ++k) {
    // Box-Muller from the portable uniform
    const double a = std::sqrt(-2.0 * std::log(1.0 - g.next())), t = 2.0 * kPi * g.next();
    const double z1 = a * std::cos(t), z2 = a * std::sin(t);
    // on the log scale the relative target's noise is 0.5 se / (1 + r) near the centre
    const double u0 = g.next() - 0.5, u1 = g.next() - 0.5;
    h.push_back(point({u0, u1, 0.0}, 0.5 * 0.04 * z1 / (1.0 + c.targets.rows[0].residual), 0.5 * 0.03 * z2));
  }
  const RegressionJacobian j = regression_jacobian(h, c, active, {false, true}, 1.0);
  REQUIRE(j.ok);
  CHECK(j.points == 401);
  CHECK(j.jitter == Approx(0.5).epsilon(0.06));
  // slope standard error: 0.5 / sqrt(n var(u)), var(u) = 1/12 for a uniform of width 1
  const double sb = 0.5 / std::sqrt(400.0 / 12.0);
  const double one_rc = 1.0 + c.targets.rows[0].residual;
  CHECK(std::abs(j.jac[0] - one_rc * 0.8 / 0.04) < 4 * sb);
  CHECK(std::abs(j.jac[3] - 0.4 / 0.03) < 4 * sb);
}

TEST_CASE("regression Jacobian: too few points, or points that do not span every direction, give no plane") {
  const std::vector<int> active = {0, 1};
  const EvaluationResult c = point({0.0, 0.0, 0.0});
  // p + 1 = 3 points: a plane through them would have no scatter left to judge it by.
  std::vector<EvaluationResult> h = {c, point({0.1, 0.0, 0.0}), point({0.0, 0.1, 0.0})};
  CHECK_FALSE(regression_jacobian(h, c, active, {false, true}, 0.3).ok);
  // Five points on the line u1 = u0: the slope across it is unknown.
  h = {c};
  for (double s : {-0.2, -0.1, 0.1, 0.2}) h.push_back(point({s, s, 0.0}));
  const RegressionJacobian j = regression_jacobian(h, c, active, {false, true}, 0.3);
  CHECK(j.points == 5);
  CHECK_FALSE(j.ok);
}

TEST_CASE("the larger of two covariances' variances, with the first one's correlations") {
  // near: se 0.1 and 0.2, correlation 0.5; region: se 0.3 and 0.1, correlation -0.9.
  const std::vector<double> near = {0.01, 0.5 * 0.1 * 0.2, 0.5 * 0.1 * 0.2, 0.04};
  const std::vector<double> region = {0.09, -0.9 * 0.3 * 0.1, -0.9 * 0.3 * 0.1, 0.01};
  const std::vector<double> c = with_larger_variances(near, region, 2);
  CHECK(c[0] == Approx(0.09).epsilon(1e-12));  // region's, the larger
  CHECK(c[3] == Approx(0.04).epsilon(1e-12));  // near's, the larger
  CHECK(c[1] / std::sqrt(c[0] * c[3]) == Approx(0.5).epsilon(1e-12));
  CHECK(c[1] == c[2]);
  // Positive definite still: the determinant of a 2 x 2 with |r| < 1.
  CHECK(c[0] * c[3] - c[1] * c[2] > 0.0);
  // Nothing raised when near is the larger everywhere.
  CHECK(with_larger_variances(region, std::vector<double>(4, 0.0), 2) == region);
}
