#include "calibration/calibrate/surrogate_search.hpp"
#include "calibration/calibrate/nlopt_run.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "doe/latin_hypercube.hpp"
#include "doe/linear_model.hpp"
#include "doe/model_terms.hpp"

namespace bpmcal::calib {

namespace {

double response_of(const TargetRow& r) {
  if (!std::isfinite(r.achieved)) return kNaN;
  if (target_is_distance(r.kind)) return r.achieved;
  return r.achieved > 0.0 ? std::log(r.achieved) : kNaN;
}

double term_value(const doe::Term& t, const std::vector<double>& u) {
  double v = 1.0;
  for (std::size_t j = 0; j < t.power.size(); ++j)
    for (int p = 0; p < t.power[j]; ++p) v *= u[j];
  return v;
}

struct FittedTarget {
  SurrogateModel model;
  std::vector<doe::Term> terms;  // parallel to coef after the intercept
  bool ok = false;
};

// Second-order model in the p active parameters (interactions dropped when the points are too
// few for them), plus a main effect of each of the q inactive ones. The screening corners hold
// the inactive parameters at their extremes: fitted without those terms, their effects (small,
// but over a decade of range not nil) were noise to the active parameters' surface, whose
// predicted R^2 then fell below min_r2 and sent the search to direct BOBYQA on the rough
// simulations (the twin experiment; docs/calibration.md, "Stages"). The model kept is the one at the inactive
// parameters' centre (coded 0), where the later stages hold them: the active terms alone.
// order: 2 second-order, 1 linear, 0 constant (in the active parameters).
FittedTarget fit_target(const std::string& name, const std::vector<std::vector<double>>& u,
                        const std::vector<std::vector<double>>& z, const std::vector<double>& y, int p, int order) {
  FittedTarget f;
  f.model.target = name;
  const int q = z.empty() ? 0 : static_cast<int>(z.front().size());
  const int d = p + q;
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < y.size(); ++i)
    if (std::isfinite(y[i])) rows.push_back(i);
  // An inactive parameter that does not vary over the rows has no column.
  std::vector<doe::Term> inactive_terms;
  for (int j = 0; j < q; ++j) {
    bool varies = false;
    for (std::size_t r : rows) varies = varies || z[r][static_cast<std::size_t>(j)] != z[rows.front()][static_cast<std::size_t>(j)];
    if (varies) inactive_terms.push_back(doe::main_effect(d, p + j));
  }
  std::vector<doe::Term> terms;
  for (int j = 0; j < p; ++j) terms.push_back(doe::main_effect(d, j));
  const std::size_t linear = terms.size();
  std::vector<doe::Term> second;
  for (int i = 0; i < p; ++i)
    for (int j = i + 1; j < p; ++j) second.push_back(doe::interaction(d, i, j));
  std::vector<doe::Term> squares;
  for (int j = 0; j < p; ++j) squares.push_back(doe::square(d, j));
  auto with = [&](bool interactions, bool sq) {
    std::vector<doe::Term> t(terms.begin(), terms.begin() + static_cast<long>(order >= 1 ? linear : 0));
    if (interactions) t.insert(t.end(), second.begin(), second.end());
    if (sq) t.insert(t.end(), squares.begin(), squares.end());
    t.insert(t.end(), inactive_terms.begin(), inactive_terms.end());
    return t;
  };
  terms = with(order >= 2, order >= 2);
  if (order >= 2 && rows.size() < terms.size() + 3) terms = with(false, true);
  if (rows.size() < terms.size() + 2) terms = with(false, false);
  if (rows.size() < terms.size() + 2) return f;
  doe::FitRequest req;
  req.coded.resize(static_cast<long>(rows.size()), d);
  req.y.resize(static_cast<long>(rows.size()));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (int j = 0; j < p; ++j) req.coded(static_cast<long>(r), j) = u[rows[r]][static_cast<std::size_t>(j)];
    for (int j = 0; j < q; ++j) req.coded(static_cast<long>(r), p + j) = z[rows[r]][static_cast<std::size_t>(j)];
    req.y(static_cast<long>(r)) = y[rows[r]];
  }
  req.terms = terms;
  const doe::LinearFit fit = doe::fit_linear_model(req);
  for (std::size_t c = 0; c < fit.columns.size(); ++c) {
    const auto& col = fit.columns[c];
    doe::Term kept;
    if (col.kind == doe::ColumnKind::intercept) {
      kept = doe::Term{std::vector<int>(static_cast<std::size_t>(p), 0)};
      f.model.terms.push_back("1");
    } else if (col.kind == doe::ColumnKind::term) {
      bool inactive = false;
      for (int j = p; j < d; ++j) inactive = inactive || col.term.power[static_cast<std::size_t>(j)] > 0;
      if (inactive) continue;  // zero at the inactive parameters' centre
      kept = doe::Term{std::vector<int>(col.term.power.begin(), col.term.power.begin() + p)};
      f.model.terms.push_back(col.label);
    } else {
      continue;
    }
    f.terms.push_back(kept);
    f.model.powers.push_back(kept.power);
    f.model.coef.push_back(fit.beta(static_cast<long>(c)));
  }
  f.model.r2 = fit.r2;
  f.model.r2_pred = std::isfinite(fit.r2_pred) ? fit.r2_pred : 0.0;
  f.model.points = static_cast<int>(rows.size());
  f.model.order = order >= 2 ? "quadratic" : order == 1 ? "linear" : "constant";
  f.ok = true;
  return f;
}

double predict(const FittedTarget& f, const std::vector<double>& u) {
  double v = 0.0;
  for (std::size_t c = 0; c < f.terms.size(); ++c) v += f.model.coef[c] * term_value(f.terms[c], u);
  return v;
}

double objective_from(const std::vector<TargetWeight>& w, const std::vector<double>& measured,
                      const std::vector<double>& pred) {
  double obj = 0.0;
  for (std::size_t t = 0; t < w.size(); ++t) {
    double r;
    if (target_is_distance(w[t].kind)) r = std::max(0.0, pred[t]);
    else r = (std::exp(pred[t]) - measured[t]) / measured[t];
    obj += w[t].weight * r * r;
  }
  return obj;
}

std::vector<double> to_full(const std::vector<double>& u, const std::vector<int>& active, int k) {
  std::vector<double> x(static_cast<std::size_t>(k), 0.0);
  for (std::size_t a = 0; a < active.size(); ++a) x[static_cast<std::size_t>(active[a])] = u[a];
  return x;
}

std::vector<double> to_active(const std::vector<double>& x, const std::vector<int>& active) {
  std::vector<double> u;
  for (int a : active) u.push_back(x[static_cast<std::size_t>(a)]);
  return u;
}

// The free parameters the screening left active (active = true) or fixed (active = false).
std::vector<int> indices_where(const std::vector<bool>& active, int k, bool value) {
  std::vector<int> out;
  for (int j = 0; j < k; ++j)
    if (active[static_cast<std::size_t>(j)] == value) out.push_back(j);
  return out;
}

// The measured value of each target (the surrogate objective needs them).
std::vector<double> measured_values(const EvaluationResult* any, std::size_t targets) {
  std::vector<double> measured;
  for (std::size_t t = 0; t < targets; ++t) measured.push_back(any ? any->targets.rows[t].measured : kNaN);
  return measured;
}

// 1. Space-filling runs over the active parameters (maximin Latin hypercube), while the budget
// allows; returns their evaluations' seq.
std::vector<int> space_filling_runs(Evaluator& ev, const FittingOptions& fitting, std::uint64_t seed,
                                    const std::vector<int>& active, int k, int reserve) {
  std::vector<int> seqs;
  if (fitting.lhs_runs <= 0) return seqs;
  const int p = static_cast<int>(active.size());
  doe::LhsOptions lo;
  lo.runs = fitting.lhs_runs;
  lo.seed = seed;
  const doe::Design lhs = doe::latin_hypercube(p, lo);
  for (int i = 0; i < lhs.runs() && ev.budget_left() > reserve; ++i) {
    std::vector<double> u(static_cast<std::size_t>(p));
    for (int j = 0; j < p; ++j) u[static_cast<std::size_t>(j)] = lhs.coded(i, j);
    seqs.push_back(ev.evaluate(to_full(u, active, k), "fitting design").seq);
  }
  return seqs;
}

// Points for the fit: nearest the centre first (max-norm in the active coordinates), those
// within twice the radius, and at least enough for a full quadratic.
std::vector<std::size_t> fit_points(const std::vector<EvaluationResult>& history, const std::vector<double>& center,
                                    const std::vector<int>& active, double radius) {
  const int p = static_cast<int>(active.size());
  std::vector<std::size_t> order(history.size());
  std::iota(order.begin(), order.end(), 0);
  auto dist = [&](std::size_t i) {
    const auto u = to_active(history[i].coded, active);
    double d = 0.0;
    for (int j = 0; j < p; ++j) d = std::max(d, std::abs(u[static_cast<std::size_t>(j)] - center[static_cast<std::size_t>(j)]));
    return d;
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return dist(a) < dist(b); });
  const std::size_t quad_terms = static_cast<std::size_t>(1 + 2 * p + p * (p - 1) / 2);
  std::vector<std::size_t> use;
  for (std::size_t i : order)
    if (dist(i) <= 2.0 * radius || use.size() < quad_terms + 4) use.push_back(i);
  return use;
}

// Per target: the second-order surface; if it predicts badly, the linear one; if that too,
// the target is noise at this scale (a Weibull modulus of 32 rocks, whose rocks flip
// between chip, fracture and no breakage) and enters the surrogate as its mean, leaving
// the verification runs to judge it. The surrogate is used while the targets it models
// carry at least 80 % of the weight; else direct search. (At half, the ctest twin's
// surrogate dropped its median compression, a third of its weight, and the twin failed on
// five lab seeds of six: kn beyond two standard errors, or sigma_c 12 % low; at 80 % it
// goes to direct search, as before, and passes on four of six.)
struct SurrogateFits {
  std::vector<FittedTarget> fits;
  bool adequate = true;
};

SurrogateFits fit_surrogate(const std::vector<EvaluationResult>& history, const std::vector<std::size_t>& use,
                            const std::vector<int>& active, const std::vector<int>& inactive,
                            const std::vector<TargetWeight>& targets, double min_r2) {
  const int p = static_cast<int>(active.size());
  std::vector<std::vector<double>> us, zs;
  for (std::size_t i : use) {
    us.push_back(to_active(history[i].coded, active));
    zs.push_back(to_active(history[i].coded, inactive));
  }
  SurrogateFits out;
  double modelled = 0.0, total = 0.0;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    std::vector<double> y;
    for (std::size_t i : use) y.push_back(response_of(history[i].targets.rows[t]));
    const std::string name = target_name(targets[t].kind);
    FittedTarget f = fit_target(name, us, zs, y, p, 2);
    if (f.ok && f.model.r2_pred < min_r2) {
      FittedTarget g = fit_target(name, us, zs, y, p, 1);
      if (g.ok && g.model.r2_pred > f.model.r2_pred) f = g;
    }
    if (f.ok && f.model.r2_pred < min_r2) f = fit_target(name, us, zs, y, p, 0);
    if (!f.ok) out.adequate = false;
    total += targets[t].weight;
    if (f.ok && f.model.order != "constant") modelled += targets[t].weight;
    out.fits.push_back(f);
  }
  if (!(modelled >= 0.8 * total)) out.adequate = false;
  return out;
}

// The surrogate's minimum in the trust region about `center`: a global search (CRS2) then
// BOBYQA from the better of it and the centre. Returns the point (active coordinates).
std::vector<double> minimise_surrogate(const std::vector<FittedTarget>& fits, const std::vector<TargetWeight>& targets,
                                       const std::vector<double>& measured, const std::vector<double>& center,
                                       double radius, double& fval) {
  const int p = static_cast<int>(center.size());
  auto surrogate = [&](const std::vector<double>& u) {
    std::vector<double> pred;
    for (const auto& f : fits) pred.push_back(predict(f, u));
    return objective_from(targets, measured, pred);
  };
  std::vector<double> lo(static_cast<std::size_t>(p)), hi(static_cast<std::size_t>(p));
  for (int j = 0; j < p; ++j) {
    lo[static_cast<std::size_t>(j)] = std::max(-1.0, center[static_cast<std::size_t>(j)] - radius);
    hi[static_cast<std::size_t>(j)] = std::min(1.0, center[static_cast<std::size_t>(j)] + radius);
  }
  auto f_c = [](unsigned n, const double* x, double*, void* data) -> double {
    auto* fn = static_cast<std::function<double(const std::vector<double>&)>*>(data);
    return (*fn)(std::vector<double>(x, x + n));
  };
  std::function<double(const std::vector<double>&)> fn = surrogate;
  std::vector<double> u = center;
  fval = surrogate(u);
  nlopt::opt g(nlopt::GN_CRS2_LM, static_cast<unsigned>(p));
  g.set_lower_bounds(lo);
  g.set_upper_bounds(hi);
  g.set_min_objective(f_c, &fn);
  g.set_maxeval(3000);
  std::vector<double> x = u;
  double fx = fval;
  optimize_keeping_best(g, x, fx);
  if (fx < fval) u = x, fval = fx;
  nlopt::opt l(nlopt::LN_BOBYQA, static_cast<unsigned>(p));
  l.set_lower_bounds(lo);
  l.set_upper_bounds(hi);
  l.set_min_objective(f_c, &fn);
  l.set_maxeval(1000);
  l.set_xtol_abs(1e-6);
  x = u;
  fx = fval;
  optimize_keeping_best(l, x, fx);
  if (fx < fval) u = x, fval = fx;
  return u;
}

// 2.-3. Trust-region rounds on the surrogate, each verified by a simulation; sets fr.direct when
// the surrogate is inadequate. Returns the final trust-region radius (coded).
double trust_region_rounds(Evaluator& ev, const CalibrationSpec& spec, const std::vector<int>& inactive,
                           const std::vector<double>& measured, int reserve, FittingResult& fr) {
  const int k = static_cast<int>(fr.active.size() + inactive.size());
  double radius = 1.0;
  nlopt::srand(spec.seed);
  for (int it = 1; it <= spec.fitting.max_iterations && ev.budget_left() > reserve; ++it) {
    const EvaluationResult best = *ev.best();
    const std::vector<double> center = to_active(best.coded, fr.active);
    const std::vector<std::size_t> use = fit_points(ev.history(), center, fr.active, radius);
    const SurrogateFits sf = fit_surrogate(ev.history(), use, fr.active, inactive, spec.targets, spec.fitting.min_r2);
    fr.models.clear();
    for (const auto& f : sf.fits) fr.models.push_back(f.model);
    SearchRound round;
    round.iteration = it;
    round.center = best.coded;
    round.radius = radius;
    if (!sf.adequate) {
      fr.direct = true;
      fr.note = "surrogate inadequate (the targets with predicted R^2 of at least " + std::to_string(spec.fitting.min_r2) +
                " carry less than 80 % of the weight, or too few points) in round " + std::to_string(it) +
                ": direct BOBYQA on the simulations";
      break;
    }
    double fval = 0.0;
    const std::vector<double> u = minimise_surrogate(sf.fits, spec.targets, measured, center, radius, fval);
    round.method = "surrogate";
    round.predicted = fval;
    round.candidate = to_full(u, fr.active, k);
    // Inactive parameters stay where the best point has them (the centre after screening).
    for (int j : inactive) round.candidate[static_cast<std::size_t>(j)] = 0.0;
    const EvaluationResult e = ev.evaluate(round.candidate, "fitting");
    round.seq = e.seq;
    round.achieved = e.objective;
    round.improved = e.objective < best.objective * (1.0 - spec.fitting.tolerance);
    fr.rounds.push_back(round);
    if (!round.improved) radius *= spec.fitting.trust_shrink;
    if (radius < 0.05) break;
  }
  return radius;
}

// 4. Direct search (BOBYQA) on the simulations when the surrogate is not to be trusted, from the
// best point, with the budget left above the reserve.
void direct_search(Evaluator& ev, double radius, int reserve, FittingResult& fr) {
  const int p = static_cast<int>(fr.active.size());
  const EvaluationResult best = *ev.best();
  const int evals = ev.budget_left() - reserve;
  std::function<double(const std::vector<double>&)> fn = [&](const std::vector<double>& u) {
    std::vector<double> x = best.coded;
    for (int a = 0; a < p; ++a) x[static_cast<std::size_t>(fr.active[static_cast<std::size_t>(a)])] = u[static_cast<std::size_t>(a)];
    if (ev.budget_left() <= reserve) return ev.best()->objective + 1.0;
    const EvaluationResult e = ev.evaluate(x, "direct search");
    SearchRound r;
    r.iteration = static_cast<int>(fr.rounds.size()) + 1;
    r.method = "direct";
    r.candidate = e.coded;
    r.center = best.coded;
    r.radius = radius;
    r.achieved = e.objective;
    r.seq = e.seq;
    r.improved = e.objective < best.objective;
    fr.rounds.push_back(r);
    return e.objective;
  };
  auto f_c = [](unsigned n, const double* x, double*, void* data) -> double {
    auto* f = static_cast<std::function<double(const std::vector<double>&)>*>(data);
    return (*f)(std::vector<double>(x, x + n));
  };
  nlopt::opt l(nlopt::LN_BOBYQA, static_cast<unsigned>(p));
  l.set_lower_bounds(std::vector<double>(static_cast<std::size_t>(p), -1.0));
  l.set_upper_bounds(std::vector<double>(static_cast<std::size_t>(p), 1.0));
  l.set_min_objective(f_c, &fn);
  l.set_maxeval(evals);
  l.set_initial_step(std::max(0.05, 0.25 * radius));
  std::vector<double> x = to_active(best.coded, fr.active);
  double fx = 0.0;
  optimize_keeping_best(l, x, fx);
}

}  // namespace

double surrogate_objective(const std::vector<SurrogateModel>& models, const std::vector<TargetWeight>& weights,
                           const std::vector<double>& measured, const std::vector<double>& u) {
  std::vector<double> pred;
  for (const auto& m : models) {
    double v = 0.0;
    for (std::size_t c = 0; c < m.coef.size(); ++c) v += m.coef[c] * term_value(doe::Term{m.powers[c]}, u);
    pred.push_back(v);
  }
  return objective_from(weights, measured, pred);
}

FittingResult run_fitting(Evaluator& ev, const CalibrationSpec& spec, const ScreeningResult& screening, int reserve) {
  FittingResult fr;
  const int k = static_cast<int>(spec.free_parameters().size());
  fr.active = indices_where(screening.active, k, true);
  const std::vector<int> inactive = indices_where(screening.active, k, false);
  std::vector<double> measured = measured_values(ev.best(), spec.targets.size());
  if (!ev.best()) ev.evaluate(std::vector<double>(static_cast<std::size_t>(k), 0.0), "fitting design");
  if (measured.empty() || !std::isfinite(measured[0])) measured = measured_values(ev.best(), spec.targets.size());
  fr.design_seq = space_filling_runs(ev, spec.fitting, spec.seed, fr.active, k, reserve);
  const double radius = trust_region_rounds(ev, spec, inactive, measured, reserve, fr);
  if (fr.direct && ev.budget_left() > reserve) direct_search(ev, radius, reserve, fr);
  return fr;
}

}  // namespace bpmcal::calib
