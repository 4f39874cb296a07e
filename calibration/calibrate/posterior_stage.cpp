#include "calibration/calibrate/posterior_stage.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "calibration/calibrate/gp_emulator.hpp"
#include "calibration/calibrate/posterior_sampler.hpp"
#include "calibration/calibrate/sequential_design.hpp"

namespace bpmcal::calib {

namespace {

// One relative target's evaluations as emulator data: ln(achieved) with the variance of ln its
// own rocks give ((se / value)^2, first order), and the measured ln value with its error.
struct TargetData {
  std::size_t row = 0;  // index into TargetEvaluation::rows
  std::string name;
  GpData data;
  double measured_ln = 0.0, measured_se_ln = 0.0;
  double batch_variance = 0.0;  // the median per-point variance: the shared rocks' error
};

std::vector<TargetData> collect(const std::vector<EvaluationResult>& history, const CalibrationSpec& spec) {
  const std::size_t d = spec.free_parameters().size();
  std::vector<TargetData> out;
  for (std::size_t k = 0; k < spec.targets.size(); ++k) {
    if (target_is_distance(spec.targets[k].kind)) continue;
    TargetData t;
    t.row = k;
    t.name = target_name(spec.targets[k].kind);
    std::vector<std::vector<double>> u;
    std::vector<double> y, v;
    double measured = kNaN, measured_se = kNaN;
    for (const auto& e : history) {
      if (k >= e.targets.rows.size() || e.coded.size() != d) continue;
      const TargetRow& r = e.targets.rows[k];
      measured = r.measured;
      measured_se = r.measured_se;
      if (!(r.achieved > 0.0) || !std::isfinite(r.achieved) || !(r.achieved_se > 0.0)) continue;
      u.push_back(e.coded);
      y.push_back(std::log(r.achieved));
      v.push_back((r.achieved_se / r.achieved) * (r.achieved_se / r.achieved));
    }
    if (!(measured > 0.0) || !(measured_se > 0.0) || u.size() < 2 * d + 2) continue;
    t.measured_ln = std::log(measured);
    t.measured_se_ln = measured_se / measured;
    t.data.u.resize(static_cast<Eigen::Index>(u.size()), static_cast<Eigen::Index>(d));
    t.data.y.resize(static_cast<Eigen::Index>(u.size()));
    t.data.noise_variance.resize(static_cast<Eigen::Index>(u.size()));
    for (std::size_t i = 0; i < u.size(); ++i) {
      for (std::size_t j = 0; j < d; ++j) t.data.u(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = u[i][j];
      t.data.y(static_cast<Eigen::Index>(i)) = y[i];
      t.data.noise_variance(static_cast<Eigen::Index>(i)) = v[i];
    }
    std::vector<double> sorted = v;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
    t.batch_variance = sorted[sorted.size() / 2];
    out.push_back(std::move(t));
  }
  return out;
}

bool box_corner(const Eigen::MatrixXd& u, Eigen::Index i) {
  return (u.row(i).array().abs() - 1.0).abs().maxCoeff() < 1e-9;
}

// The predicted R2 over the points that are not corners of the box (EmulatorFit).
void interior_r2(const GpData& d, const GpLeaveOneOut& l, EmulatorFit& f) {
  std::vector<bool> keep(static_cast<std::size_t>(d.y.size()));
  for (Eigen::Index i = 0; i < d.y.size(); ++i) keep[static_cast<std::size_t>(i)] = !box_corner(d.u, i);
  f.interior_points = static_cast<int>(std::count(keep.begin(), keep.end(), true));
  f.interior_predicted_r2 = predicted_r2_over(d.y, l, keep);
}

struct Emulated {
  std::vector<std::unique_ptr<GpEmulator>> emulators;
  std::vector<TargetModel> models;
  std::vector<EmulatorFit> fits;
  std::vector<AnchorOffset> offsets;  // with an anchor: one per fitted emulator
};

// The anchor's rocks at the result u* (posterior_stage.hpp, "The anchor").
struct Anchor {
  EvaluationResult fresh;
  Eigen::VectorXd u;
};

AnchorOffset anchor_offset(const TargetData& t, const GpEmulator& g, const Anchor& a) {
  AnchorOffset none;
  none.target = t.name;
  none.prior_se = none.offset_se = std::sqrt(t.batch_variance);
  if (t.row >= a.fresh.targets.rows.size()) return none;
  const TargetRow& r = a.fresh.targets.rows[t.row];
  if (!(r.achieved > 0.0) || !std::isfinite(r.achieved) || !(r.achieved_se > 0.0) || !std::isfinite(r.achieved_se)) return none;
  const GpPrediction p = g.predict(a.u);
  return batch_offset(t.name, p.mean, p.latent_variance, std::log(r.achieved), r.achieved_se / r.achieved, t.batch_variance);
}

// The nugget is the independent part of each evaluation's noise, fitted (gp_emulator.hpp, "Why
// lambda"): with common random numbers most of a batch's error is the surface's shared offset,
// which the likelihood carries once as the batch term. On the main job's final emulators the
// marginal likelihood puts lambda at 0.21 (median compression), 0.57 (mean strength) and 0.74
// (Weibull modulus), 6-20 higher than at lambda = 1; a common noise s_c^2 beside it lowered the
// predicted R2. It does not narrow the posterior (docs/notes/2026-12-25-noise-scale-and-floor.md).
GpOptions emulator_options() {
  GpOptions o;
  o.fit_noise_scale = true;
  return o;
}

Emulated emulate(const std::vector<TargetData>& targets, const Anchor* anchor) {
  Emulated e;
  for (const auto& t : targets) {
    e.emulators.push_back(std::make_unique<GpEmulator>(fit_gp_emulator(t.data, emulator_options())));
    const GpEmulator& g = *e.emulators.back();
    EmulatorFit f;
    f.target = t.name;
    f.points = static_cast<int>(t.data.y.size());
    f.predicted_r2 = kNaN;
    f.ok = g.ok();
    f.message = g.message();
    f.independent_noise = std::exp(g.hyperparameters().log_noise_scale);
    if (g.ok()) {
      const GpLeaveOneOut l = g.leave_one_out();
      f.predicted_r2 = l.predicted_r2;
      interior_r2(t.data, l, f);
    }
    e.fits.push_back(f);
    if (!g.ok()) continue;
    double measured = t.measured_ln, batch = t.batch_variance;
    if (anchor) {
      const AnchorOffset o = anchor_offset(t, g, *anchor);
      if (o.used) {
        measured += o.offset;
        batch = o.offset_se * o.offset_se;
      }
      e.offsets.push_back(o);
    }
    e.models.push_back({&g, measured, t.measured_se_ln, [batch](const Eigen::VectorXd&) { return batch; }});
  }
  return e;
}

// Adds `points` evaluations where the posterior-weighted emulator variance is largest.
int design_round(Evaluator& ev, const std::vector<TargetData>& targets, const Emulated& em, const PosteriorSamples& s,
                 int points, std::uint64_t seed) {
  const Eigen::MatrixXd& existing = targets.front().data.u;
  Eigen::VectorXd planned(static_cast<Eigen::Index>(em.models.size()));
  std::size_t m = 0;
  for (std::size_t k = 0; k < targets.size(); ++k)
    if (em.fits[k].ok) planned(static_cast<Eigen::Index>(m++)) = targets[k].batch_variance;
  SequentialDesignOptions o;
  o.points = points;
  o.seed = seed;
  const SequentialDesign next = next_evaluations(em.models, s.u, existing, planned, o);
  for (Eigen::Index i = 0; i < next.points.rows(); ++i) {
    std::vector<double> coded(static_cast<std::size_t>(next.points.cols()));
    for (Eigen::Index j = 0; j < next.points.cols(); ++j) coded[static_cast<std::size_t>(j)] = next.points(i, j);
    ev.evaluate(coded, "posterior design");
  }
  return static_cast<int>(next.points.rows());
}

// The emulators make a density evaluation cost microseconds, so the final posterior is sampled
// long enough for every parameter's split R-hat to fall below 1.1 on a bent ridge: 4 ensembles
// of 32 walkers, 3000 steps of burn-in and 6000 kept at every 20th (the stretch + DE moves'
// autocorrelation on the twins' posteriors is some tens of steps; with 48 design points the
// ridge is sharper, and half this length left R-hat at 1.15-1.17 on two of eight twins). The
// design rounds only need where the posterior's weight is.
SamplerOptions sampler_options(int d, std::uint64_t seed, bool final_run) {
  SamplerOptions o;
  o.walkers = std::max(32, 2 * d + 4);  // even and above the stretch move's 2 d + 2
  o.chains = final_run ? 4 : 3;
  o.burn_in = final_run ? 3000 : 300;
  o.steps = final_run ? 6000 : 600;
  o.thin = final_run ? 20 : 4;
  o.seed = seed;
  o.find_mode = final_run;
  return o;
}

// The products the data fix, named for the user: the bond strength with the bond's size,
// shear-to-tensile ratio and spread (the critical bond force, Potyondy & Cundall 2004, eq. 7;
// the spread lowers a rock's strength, its weakest bonds breaking first) and the contact
// modulus with the bond stiffness (a rock's stiffness under the platens: both scale the force
// at a given compression, so their product with exponents summing to 1 is a stiffness, the
// level the curves see; G x kn^e would be G's width at a fixed kn). The strength also
// over every free parameter: how well it is known once the others are set (its conditional
// width), since a rock's strength also moves with the stiffnesses that carry the load to its
// bonds, which these targets leave open. (The stiffness over every parameter is not given: on
// eight twins its intervals held the truth in 6, and its product mixed the strengths in.)
SummaryOptions summary_options() {
  SummaryOptions o;
  const std::vector<std::string> strength = {"sigma_c", "radius_multiplier", "tau_ratio", "strength_cov"};
  const std::vector<std::string> stiffness = {"shear_modulus", "kn", "ks_ratio"};
  auto join = [](std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  o.combinations = {{"strength", strength, {}},
                    {"stiffness", {"shear_modulus", "kn"}, {"shear_modulus", "kn"}},
                    {"strength (every parameter)", join(strength, stiffness), {}}};
  return o;
}

// The lab's floor (posterior_stage.hpp): the named combinations over the posterior with the
// emulators taken as exact and no batch term; `max_r_hat` its sampler's largest R-hat.
std::vector<ParameterCombination> lab_floor(std::vector<TargetModel> models, const std::vector<doe::Factor>& factors, int d,
                                            std::uint64_t seed, double& max_r_hat) {
  for (auto& m : models) {
    m.emulator_variance = false;
    m.batch_variance = {};
  }
  SamplerOptions so = sampler_options(d, seed, true);
  so.find_mode = false;
  const PosteriorSamples s = sample_posterior(calibration_log_posterior(models), d, so);
  max_r_hat = s.r_hat.size() ? s.r_hat.maxCoeff() : kNaN;
  std::vector<ParameterCombination> out;
  if (!s.ok) return out;
  for (const auto& c : summary_options().combinations) out.push_back(best_combination(s.u, factors, c));
  return out;
}

}  // namespace

AnchorOffset batch_offset(const std::string& target, double batch_ln, double latent_variance, double fresh_ln,
                          double fresh_se_ln, double batch_variance) {
  AnchorOffset o;
  o.target = target;
  o.prior_se = o.offset_se = std::sqrt(std::max(0.0, batch_variance));
  const double s2 = latent_variance + fresh_se_ln * fresh_se_ln, b2 = batch_variance;
  if (!(std::isfinite(batch_ln) && std::isfinite(fresh_ln) && std::isfinite(s2) && b2 >= 0.0 && s2 >= 0.0 && b2 + s2 > 0.0))
    return o;
  o.batch_ln = batch_ln;
  o.fresh_ln = fresh_ln;
  o.fresh_se_ln = fresh_se_ln;
  o.offset = (batch_ln - fresh_ln) * b2 / (b2 + s2);
  o.offset_se = std::sqrt(b2 * s2 / (b2 + s2));
  o.used = true;
  return o;
}

PosteriorStageResult run_posterior(Evaluator& ev, const CalibrationSpec& spec, const PosteriorStageOptions& o,
                                   const EvaluationResult* at) {
  PosteriorStageResult r;
  if (!o.enabled) {
    r.message = "not asked for ([posterior] enabled = false)";
    return r;
  }
  const auto free = spec.free_parameters();
  const int d = static_cast<int>(free.size());
  std::vector<TargetData> targets = collect(ev.history(), spec);
  if (targets.empty()) {
    r.message = "no relative target has enough evaluations with a standard error (" + std::to_string(2 * d + 2) + " needed)";
    return r;
  }
  std::unique_ptr<Anchor> anchor;
  if (at && !ev.anchor_plan().empty() && at->coded.size() == free.size()) {
    anchor = std::make_unique<Anchor>(Anchor{ev.anchor(*at), Eigen::Map<const Eigen::VectorXd>(at->coded.data(), d)});
    r.anchor_tests = static_cast<int>(ev.anchor_plan().size());
  }
  ev.add_budget(o.rounds * o.points_per_round);
  ev.planned += o.rounds * o.points_per_round;
  for (int round = 0; round < o.rounds; ++round) {
    const Emulated em = emulate(targets, anchor.get());
    if (em.models.empty()) break;
    const PosteriorSamples s = sample_posterior(calibration_log_posterior(em.models), d, sampler_options(d, o.seed + 10 * round, false));
    if (!s.ok) break;
    r.added_evaluations += design_round(ev, targets, em, s, o.points_per_round, o.seed + 10 * round);
    targets = collect(ev.history(), spec);
  }
  const Emulated em = emulate(targets, anchor.get());
  r.emulators = em.fits;
  r.anchor = em.offsets;
  if (em.models.empty()) {
    r.message = "no emulator could be fitted: " + em.fits.front().message;
    return r;
  }
  const PosteriorSamples s = sample_posterior(calibration_log_posterior(em.models), d, sampler_options(d, o.seed + 1000, true));
  r.samples = static_cast<int>(s.u.rows());
  r.acceptance_rate = s.acceptance_rate;
  r.max_r_hat = s.r_hat.size() ? s.r_hat.maxCoeff() : kNaN;
  r.min_ess = s.ess.size() ? s.ess.minCoeff() : kNaN;
  r.r_hat = s.r_hat;
  r.ess = s.ess;
  if (!s.ok) {
    r.message = "the sampler did not converge: " + s.message;
    return r;
  }
  std::vector<doe::Factor> factors;
  for (const auto* p : free) factors.push_back(p->factor);
  r.summary = summarise_posterior(s.u, factors, summary_options());
  r.floor = lab_floor(em.models, factors, d, o.seed + 2000, r.floor_max_r_hat);
  r.information = target_information(em.models, s.mode);
  for (std::size_t k = 0; k < targets.size(); ++k)
    if (em.fits[k].ok) r.targets.push_back(targets[k].name);
  r.ran = true;
  if (r.max_r_hat > 1.1)
    r.message = "R-hat " + std::to_string(r.max_r_hat) + " > 1.1: the chains disagree (a second mode?); read the intervals with care";
  else if (r.floor_max_r_hat > 1.1)
    r.message = "the lab's floor: its sampler's R-hat " + std::to_string(r.floor_max_r_hat) + " > 1.1; read the floors with care";
  return r;
}

}  // namespace bpmcal::calib
