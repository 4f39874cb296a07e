#include "calibration/calibrate/surface_minimum.hpp"
#include "calibration/calibrate/nlopt_run.hpp"

#include <Eigen/Dense>
#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <functional>

#include "calibration/util/number_text.hpp"

namespace bpmcal::calib {

namespace {

constexpr double kEdge = 0.005;  // coded: 0.25 % of a range's width

// The model's evaluations: active coordinates, and log(1 + r) per relative target.
struct ModelPoints {
  std::vector<std::vector<double>> us, ys;
};

// Evaluations of the model: not screening runs, with the start's inactive parameters and every
// relative target computable.
ModelPoints model_points(const std::vector<EvaluationResult>& history, const EvaluationResult& start,
                         const std::vector<int>& active, const std::vector<std::size_t>& rel, std::size_t m) {
  std::vector<bool> is_active(start.coded.size(), false);
  for (int a : active) is_active[static_cast<std::size_t>(a)] = true;
  ModelPoints pts;
  for (const EvaluationResult& e : history) {
    if (e.stage == "screening" || e.coded.size() != start.coded.size() || e.targets.rows.size() != m) continue;
    bool keep = true;
    for (std::size_t k = 0; k < e.coded.size() && keep; ++k)
      if (!is_active[k]) keep = std::abs(e.coded[k] - start.coded[k]) <= 1e-9;
    std::vector<double> y;
    for (std::size_t t : rel) {
      const double r = e.targets.rows[t].residual;
      if (!keep || !std::isfinite(r) || r <= -1.0) {
        keep = false;
        break;
      }
      y.push_back(std::log1p(r));
    }
    if (!keep) continue;
    std::vector<double> u;
    for (int a : active) u.push_back(e.coded[static_cast<std::size_t>(a)]);
    pts.us.push_back(std::move(u));
    pts.ys.push_back(std::move(y));
  }
  return pts;
}

// Planes by least squares (column-pivoted QR: a direction the points do not span is refused).
// Returns false when refused; else B, (p + 1) x targets, and the planes' scatter in `out`.
bool fit_planes(const ModelPoints& pts, int p, const std::vector<std::size_t>& rel, const std::vector<double>& weights,
                Eigen::MatrixXd& B, SurfaceMinimum& out) {
  const int n = static_cast<int>(pts.us.size());
  Eigen::MatrixXd X(n, p + 1);
  Eigen::MatrixXd Y(n, static_cast<int>(rel.size()));
  for (int i = 0; i < n; ++i) {
    X(i, 0) = 1.0;
    for (int a = 0; a < p; ++a) X(i, a + 1) = pts.us[static_cast<std::size_t>(i)][static_cast<std::size_t>(a)];
    for (std::size_t t = 0; t < rel.size(); ++t) Y(i, static_cast<int>(t)) = pts.ys[static_cast<std::size_t>(i)][t];
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  if (qr.rank() < p + 1) return false;
  B = qr.solve(Y);
  const Eigen::MatrixXd E = X * B - Y;
  out.scatter = std::sqrt(E.squaredNorm() / (static_cast<double>(n) * static_cast<double>(rel.size())));
  out.scatter_objective = 0.0;
  for (std::size_t t = 0; t < rel.size(); ++t)
    out.scatter_objective += weights[rel[t]] * E.col(static_cast<int>(t)).squaredNorm() / static_cast<double>(n);
  return true;
}

// The span of the evaluations, per active parameter: the planes are not extrapolated past it
// (a span within kEdge of a range's end reaches the end).
void evaluation_span(const std::vector<std::vector<double>>& us, int p, std::vector<double>& low,
                     std::vector<double>& high) {
  low.assign(static_cast<std::size_t>(p), 1.0);
  high.assign(static_cast<std::size_t>(p), -1.0);
  for (const auto& u : us)
    for (std::size_t a = 0; a < static_cast<std::size_t>(p); ++a)
      low[a] = std::min(low[a], u[a]), high[a] = std::max(high[a], u[a]);
  for (std::size_t a = 0; a < static_cast<std::size_t>(p); ++a) {
    if (low[a] <= -1.0 + kEdge) low[a] = -1.0;
    if (high[a] >= 1.0 - kEdge) high[a] = 1.0;
  }
}

// Target rel[t]'s plane at u: log(1 + r).
double plane_at(const Eigen::MatrixXd& B, std::size_t t, const std::vector<double>& u) {
  const int p = static_cast<int>(B.rows()) - 1;
  double y = B(0, static_cast<int>(t));
  for (int a = 0; a < p; ++a) y += B(a + 1, static_cast<int>(t)) * u[static_cast<std::size_t>(a)];
  return y;
}

// sum_t w_t r_t^2 with r_t = exp(plane) - 1: the objective the planes predict.
double planes_objective(const Eigen::MatrixXd& B, const std::vector<std::size_t>& rel,
                        const std::vector<double>& weights, const std::vector<double>& u) {
  double f = 0.0;
  for (std::size_t t = 0; t < rel.size(); ++t) {
    const double r = std::expm1(plane_at(B, t, u));
    f += weights[rel[t]] * r * r;
  }
  return f;
}

// A grid over the span first (the planes' objective may have several local minima in the box
// once the exponentials bend), ~10^4 points at most, then BOBYQA from its best point.
std::vector<double> grid_then_bobyqa(std::function<double(const std::vector<double>&)>& objective,
                                     const std::vector<double>& low, const std::vector<double>& high,
                                     const std::vector<double>& u0) {
  const int p = static_cast<int>(u0.size());
  const int per_axis = p <= 3 ? 21 : p == 4 ? 11 : p == 5 ? 7 : 5;
  std::vector<double> best = u0, u(static_cast<std::size_t>(p));
  double f_best = objective(u0);
  std::vector<int> idx(static_cast<std::size_t>(p), 0);
  for (;;) {
    for (std::size_t a = 0; a < static_cast<std::size_t>(p); ++a)
      u[a] = low[a] + (high[a] - low[a]) * idx[a] / (per_axis - 1);
    const double f = objective(u);
    if (f < f_best) f_best = f, best = u;
    int a = 0;
    while (a < p && ++idx[static_cast<std::size_t>(a)] == per_axis) idx[static_cast<std::size_t>(a++)] = 0;
    if (a == p) break;
  }
  // low + (high - low) * (n - 1) / (n - 1) may round past high: NLopt refuses a start outside
  // its bounds (std::invalid_argument), so the start is put back inside them.
  for (std::size_t a = 0; a < static_cast<std::size_t>(p); ++a) best[a] = std::clamp(best[a], low[a], high[a]);
  nlopt::opt local(nlopt::LN_BOBYQA, static_cast<unsigned>(p));
  local.set_lower_bounds(low);
  local.set_upper_bounds(high);
  local.set_min_objective(
      [](unsigned k, const double* x, double*, void* data) {
        return (*static_cast<std::function<double(const std::vector<double>&)>*>(data))(std::vector<double>(x, x + k));
      },
      &objective);
  local.set_maxeval(2000);
  local.set_xtol_abs(1e-7);
  std::vector<double> x = best;
  double fx = f_best;
  optimize_keeping_best(local, x, fx);
  if (fx < f_best) best = x;
  return best;
}

// The active parameter (index into `active`) whose minimum lies at an inner edge of the span
// where the start does not, or -1.
int edge_index(const std::vector<double>& best, const std::vector<double>& u0, const std::vector<double>& low,
               const std::vector<double>& high) {
  for (std::size_t a = 0; a < best.size(); ++a) {
    const double b = best[a], s0 = u0[a];
    const bool at_high = high[a] < 1.0 && b >= high[a] - kEdge && s0 < high[a] - kEdge;
    const bool at_low = low[a] > -1.0 && b <= low[a] + kEdge && s0 > low[a] + kEdge;
    if (at_high || at_low) return static_cast<int>(a);
  }
  return -1;
}

}  // namespace

SurfaceMinimum surface_minimum(const std::vector<EvaluationResult>& history, const EvaluationResult& start,
                               const std::vector<int>& active, const std::vector<double>& weights,
                               const std::vector<bool>& distance, const SurfaceMinimumOptions& options) {
  SurfaceMinimum out;
  const int p = static_cast<int>(active.size());
  const std::size_t m = weights.size();
  if (p == 0) return out.reason = "no active parameter", out;
  if (distance.size() != m || start.targets.rows.size() != m) return out.reason = "target rows do not match", out;

  // The relative targets the surface is made of, and their share of the weight.
  std::vector<std::size_t> rel;
  double w_all = 0.0, w_rel = 0.0;
  for (std::size_t t = 0; t < m; ++t) {
    w_all += weights[t];
    if (!distance[t] && weights[t] > 0.0) rel.push_back(t), w_rel += weights[t];
  }
  if (rel.empty() || !(w_rel >= options.min_weight_fraction * w_all)) {
    out.reason = "the relative targets carry less than " + std::to_string(static_cast<int>(100 * options.min_weight_fraction)) +
                 " % of the weight";
    return out;
  }

  const ModelPoints pts = model_points(history, start, active, rel, m);
  out.points = static_cast<int>(pts.us.size());
  const int need = options.min_points_per_coefficient * (p + 1);
  if (out.points < need) {
    out.reason = std::to_string(out.points) + " evaluations of the model, fewer than " + std::to_string(need);
    return out;
  }
  Eigen::MatrixXd B;
  if (!fit_planes(pts, p, rel, weights, B, out)) {
    out.reason = "the model's evaluations do not span every active direction";
    return out;
  }
  evaluation_span(pts.us, p, out.low, out.high);
  std::vector<double> u0;
  for (std::size_t a = 0; a < static_cast<std::size_t>(p); ++a)
    u0.push_back(std::clamp(start.coded[static_cast<std::size_t>(active[a])], out.low[a], out.high[a]));
  std::function<double(const std::vector<double>&)> objective = [&](const std::vector<double>& u) {
    double d2 = 0.0;
    for (int a = 0; a < p; ++a) d2 += (u[static_cast<std::size_t>(a)] - u0[static_cast<std::size_t>(a)]) *
                                      (u[static_cast<std::size_t>(a)] - u0[static_cast<std::size_t>(a)]);
    return planes_objective(B, rel, weights, u) + options.tie_break * d2;
  };
  const std::vector<double> best = grid_then_bobyqa(objective, out.low, out.high, u0);

  out.coded = start.coded;
  for (int a = 0; a < p; ++a) out.coded[static_cast<std::size_t>(active[static_cast<std::size_t>(a)])] = best[static_cast<std::size_t>(a)];
  out.predicted_objective = planes_objective(B, rel, weights, best);
  out.start_predicted_objective = planes_objective(B, rel, weights, u0);
  out.predicted_residual.assign(m, kNaN);
  for (std::size_t t = 0; t < rel.size(); ++t) out.predicted_residual[rel[t]] = std::expm1(plane_at(B, t, best));
  if (const int a = edge_index(best, u0, out.low, out.high); a >= 0) {
    out.edge_parameter = active[static_cast<std::size_t>(a)];
    out.reason = "the planes' minimum lies at the edge of the model's evaluations, where the candidate does not";
    return out;
  }
  out.ok = true;
  return out;
}

SurfaceChoice choose_by_surface(Evaluator& ev, const CalibrationSpec& spec, const ValidationResult& validation,
                                const std::vector<bool>& active) {
  SurfaceChoice c;
  c.result = validation.chosen;
  if (!validation.ran || !spec.validation.surface) return c;
  std::vector<int> act;
  for (std::size_t j = 0; j < active.size(); ++j)
    if (active[j]) act.push_back(static_cast<int>(j));
  std::vector<double> weights;
  std::vector<bool> distance;
  for (const TargetWeight& w : spec.targets) weights.push_back(w.weight), distance.push_back(target_is_distance(w.kind));
  SurfaceMinimumOptions so;
  so.tie_break = spec.validation.surface_tie_break;
  c.surface = surface_minimum(ev.history(), validation.chosen, act, weights, distance, so);
  if (c.surface.edge_parameter >= 0)
    c.surface.reason = "the planes' minimum puts " + spec.free_parameters()[static_cast<std::size_t>(c.surface.edge_parameter)]->name +
                       " at the edge of the model's evaluations, inside its range and where the candidate is not: the"
                       " targets barely tilt that direction, and the planes would run on";
  if (!c.surface.ok) return c;
  ev.planned += 2;
  const EvaluationResult at = ev.validate(ev.evaluate(c.surface.coded, "surface"));
  c.pooled_objective = at.objective;
  // Kept unless the rocks say the planes were wrong there: by more than the 95 % point of an
  // exact point's objective from the jitter alone.
  const double margin = kSurfaceMarginChi2 * c.surface.scatter_objective;
  if (at.objective <= validation.chosen.objective + margin) {
    c.result = at;
    c.used = true;
  } else {
    c.surface.reason = "its objective on the pooled rocks, " + format_significant(at.objective) + ", exceeds the candidate's " +
                       format_significant(validation.chosen.objective) + " by more than the planes' scatter allows (" + format_significant(margin) + ")";
  }
  return c;
}

}  // namespace bpmcal::calib
