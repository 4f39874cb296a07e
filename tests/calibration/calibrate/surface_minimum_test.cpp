// The minimum of the planes through the model's evaluations: where exact planes put the targets
// on their measured values, the points it must leave out, the tie-break along a level direction,
// the coded box, the scatter it reports against residuals of a known size, and its refusals.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "calibration/calibrate/surface_minimum.hpp"

using namespace bpmcal::calib;

namespace {

// Three targets at coded point (u0, u1, u2), u0 and u1 active, u2 inactive: two relative ones,
// log(1 + r1) = 0.1 + 0.5 u0 - 0.2 u1 and log(1 + r2) = -0.05 + 0.1 u0 + 0.4 u1 (both zero at
// u = (-0.1, 0.0), with 0.1 + 0.5 u0 - 0.2 u1 = 0 and -0.05 + 0.1 u0 + 0.4 u1 = 0 solved by
// hand: u1 = (0.05 - 0.1 u0) / 0.4, then 0.1 + 0.5 u0 - 0.025 + 0.05 u0 = 0, u0 = -0.075 / 0.55),
// and a distance that falls towards u0 = +1 (a surface on it would run there).
EvaluationResult point(double u0, double u1, double u2 = 0.0, const std::string& stage = "fitting", double noise = 0.0) {
  EvaluationResult e;
  e.coded = {u0, u1, u2};
  e.stage = stage;
  TargetRow a, b, d;
  a.residual = std::expm1(0.1 + 0.5 * u0 - 0.2 * u1 + noise);
  b.residual = std::expm1(-0.05 + 0.1 * u0 + 0.4 * u1 - noise);
  d.residual = 0.3 - 0.2 * u0;
  e.targets.rows = {a, b, d};
  return e;
}

const std::vector<int> kActive = {0, 1};
const std::vector<double> kWeights = {1.0, 0.5, 0.05};
const std::vector<bool> kDistance = {false, false, true};

std::vector<EvaluationResult> grid(double step) {
  std::vector<EvaluationResult> h;
  for (double a = -0.8; a <= 0.81; a += step)
    for (double b = -0.8; b <= 0.81; b += step) h.push_back(point(a, b));
  return h;
}

}  // namespace

TEST_CASE("surface minimum: exact planes give the point where the targets equal the measured values") {
  std::vector<EvaluationResult> h = grid(0.4);  // 25 points
  // Left out: screening runs (chosen before the model), another model's point (u2 elsewhere),
  // and a failed target. Each, if used, would move the planes.
  EvaluationResult screen = point(0.0, 0.0, 0.0, "screening");
  screen.targets.rows[0].residual = 2.0;
  EvaluationResult other = point(0.2, 0.2, 1.0);
  other.targets.rows[1].residual = -0.5;
  EvaluationResult failed = point(0.1, 0.1);
  failed.targets.rows[0].residual = std::nan("");
  h.push_back(screen);
  h.push_back(other);
  h.push_back(failed);

  SurfaceMinimumOptions o;
  o.tie_break = 0.0;
  const EvaluationResult start = point(0.5, -0.5);
  const SurfaceMinimum s = surface_minimum(h, start, kActive, kWeights, kDistance, o);
  REQUIRE(s.ok);
  CHECK(s.points == 25);
  const double u0 = -0.075 / 0.55, u1 = (0.05 - 0.1 * u0) / 0.4;
  CHECK(s.coded[0] == Approx(u0).margin(1e-4));
  CHECK(s.coded[1] == Approx(u1).margin(1e-4));
  CHECK(s.coded[2] == 0.0);  // the inactive parameter stays where the start has it
  CHECK(s.predicted_objective == Approx(0.0).margin(1e-8));
  CHECK(s.predicted_residual[0] == Approx(0.0).margin(1e-4));
  CHECK(std::isnan(s.predicted_residual[2]));  // the distance is not on the surface
  CHECK(s.scatter == Approx(0.0).margin(1e-12));
  // The start's predicted objective: the planes' values there, weighted.
  const double r1 = std::expm1(0.1 + 0.25 + 0.1), r2 = std::expm1(-0.05 + 0.05 - 0.2);
  CHECK(s.start_predicted_objective == Approx(1.0 * r1 * r1 + 0.5 * r2 * r2).epsilon(1e-10));
}

TEST_CASE("surface minimum: along a level direction the tie-break keeps the start's place on the ridge") {
  // One relative target of u0 + u1 alone: every point of u0 + u1 = 0.4 fits it exactly. The
  // nearest such point to the start (0.5, 0.3) is (0.3, 0.1).
  std::vector<EvaluationResult> h;
  for (double a = -0.8; a <= 0.81; a += 0.4)
    for (double b = -0.8; b <= 0.81; b += 0.4) {
      EvaluationResult e;
      e.coded = {a, b};
      e.stage = "fitting";
      TargetRow r;
      r.residual = std::expm1(0.5 * (a + b) - 0.2);
      e.targets.rows = {r};
      h.push_back(e);
    }
  EvaluationResult start = h.front();
  start.coded = {0.5, 0.3};
  const SurfaceMinimum s = surface_minimum(h, start, {0, 1}, {1.0}, {false});
  REQUIRE(s.ok);
  CHECK(s.coded[0] == Approx(0.3).margin(1e-3));
  CHECK(s.coded[1] == Approx(0.1).margin(1e-3));
  // Without the tie-break any point of the line would do; with a heavy one the start wins.
  SurfaceMinimumOptions heavy;
  heavy.tie_break = 1.0;
  const SurfaceMinimum t = surface_minimum(h, start, {0, 1}, {1.0}, {false}, heavy);
  CHECK(std::abs(t.coded[0] - 0.5) < std::abs(s.coded[0] - 0.5));
}

TEST_CASE("surface minimum: the planes are not extrapolated, and an edge of the evaluations inside the range is refused") {
  // log(1 + r) = 0.6 - 0.4 u0 is zero at u0 = 1.5, outside the coded box.
  auto plan = [](double top) {
    std::vector<EvaluationResult> h;
    for (double a : {-0.8, -0.4, 0.0, 0.4, top})
      for (double b = -0.8; b <= 0.81; b += 0.4) {
        EvaluationResult e;
        e.coded = {a, b};
        e.stage = "fitting";
        TargetRow r, q;
        r.residual = std::expm1(0.6 - 0.4 * a);
        q.residual = std::expm1(0.2 * b);
        e.targets.rows = {r, q};
        h.push_back(e);
      }
    return h;
  };
  const double r_at_top = std::expm1(0.6 - 0.4);
  // The evaluations reach 0.8 in u0: the minimum stops there, and as the start (0, 0) is not
  // there, the surface is refused.
  const std::vector<EvaluationResult> inner = plan(0.8);
  const SurfaceMinimum s = surface_minimum(inner, inner[12], {0, 1}, {1.0, 1.0}, {false, false});
  CHECK(s.high[0] == 0.8);
  CHECK(s.low[1] == -0.8);
  CHECK(s.coded[0] == Approx(0.8).margin(1e-9));
  CHECK_FALSE(s.ok);
  CHECK(s.edge_parameter == 0);
  // The same planes with evaluations at the range's end: the range stops the minimum, kept.
  const std::vector<EvaluationResult> full = plan(1.0);
  const SurfaceMinimum t = surface_minimum(full, full[12], {0, 1}, {1.0, 1.0}, {false, false});
  REQUIRE(t.ok);
  CHECK(t.edge_parameter == -1);
  CHECK(t.coded[0] == Approx(1.0).margin(1e-9));
  CHECK(t.coded[1] == Approx(0.0).margin(1e-3));
  CHECK(t.predicted_objective == Approx(r_at_top * r_at_top).epsilon(1e-4));
  // A start at the edge of the evaluations already: the edge is where the search put it too.
  EvaluationResult at_edge = inner[12];
  at_edge.coded = {0.8, 0.2};
  const SurfaceMinimum e = surface_minimum(inner, at_edge, {0, 1}, {1.0, 1.0}, {false, false});
  CHECK(e.ok);
  CHECK(e.coded[0] == Approx(0.8).margin(1e-9));
}

TEST_CASE("surface minimum: the scatter is the residuals put in, and their weighted objective") {
  // On the 3 x 3 factorial, the pattern (3 u0^2 - 2)(3 u1^2 - 2) is orthogonal to 1, u0 and u1,
  // so the planes leave it whole as their residual: rms 2 eps (values 1, -2, 4 over the grid,
  // mean square 36 / 9), in both relative targets (with opposite signs).
  const double eps = 0.01;
  std::vector<EvaluationResult> h;
  for (double a : {-0.8, 0.0, 0.8})
    for (double b : {-0.8, 0.0, 0.8}) {
      const double ua = a / 0.8, ub = b / 0.8;
      h.push_back(point(a, b, 0.0, "fitting", eps * (3 * ua * ua - 2) * (3 * ub * ub - 2)));
    }
  const SurfaceMinimum s = surface_minimum(h, h[4], kActive, kWeights, kDistance);
  REQUIRE(s.ok);
  CHECK(s.points == 9);
  CHECK(s.scatter == Approx(2 * eps).epsilon(1e-9));
  CHECK(s.scatter_objective == Approx((1.0 + 0.5) * 4 * eps * eps).epsilon(1e-9));
  // The noise is symmetric about the planes, so the minimum is that of the exact planes.
  const double u0 = -0.075 / 0.55;
  CHECK(s.coded[0] == Approx(u0).margin(2e-3));
}

TEST_CASE("surface minimum: refuses too few points, collinear points and distance-weighted targets") {
  const EvaluationResult start = point(0.0, 0.0);
  // 2 (p + 1) = 6 points are needed.
  std::vector<EvaluationResult> few = {point(0, 0), point(0.5, 0), point(0, 0.5), point(-0.5, 0), point(0, -0.5)};
  SurfaceMinimum s = surface_minimum(few, start, kActive, kWeights, kDistance);
  CHECK_FALSE(s.ok);
  CHECK(s.reason.find("fewer than 6") != std::string::npos);
  // Ten points on the line u1 = u0: no plane in two directions.
  std::vector<EvaluationResult> line;
  for (int k = 0; k < 10; ++k) line.push_back(point(-0.9 + 0.2 * k, -0.9 + 0.2 * k));
  s = surface_minimum(line, start, kActive, kWeights, kDistance);
  CHECK_FALSE(s.ok);
  CHECK(s.reason.find("span") != std::string::npos);
  // The distance carrying half the weight: the surface would leave out half the objective.
  s = surface_minimum(grid(0.4), start, kActive, {0.5, 0.5, 1.0}, kDistance);
  CHECK_FALSE(s.ok);
  CHECK(s.reason.find("80 %") != std::string::npos);
}
