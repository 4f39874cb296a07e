#include "calibration/calibrate/calibration_run.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <sstream>
#include <thread>

#include "calibration/calibrate/calibration_progress.hpp"
#include "calibration/calibrate/calibration_result.hpp"
#include "calibration/calibrate/calibration_summary.hpp"
#include "calibration/calibrate/campaign_store.hpp"
#include "calibration/calibrate/evaluator.hpp"
#include "calibration/calibrate/posterior_stage.hpp"
#include "calibration/calibrate/refinement.hpp"
#include "calibration/calibrate/screening.hpp"
#include "calibration/calibrate/surface_minimum.hpp"
#include "calibration/calibrate/surrogate_search.hpp"
#include "calibration/calibrate/validation.hpp"
#include "calibration/labdata/dataset_checks.hpp"
#include "calibration/labdata/dataset_folder.hpp"
#include "calibration/library/material_library.hpp"
#include "calibration/library/material_record.hpp"
#include "calibration/protocols/bed_output.hpp"
#include "calibration/util/atomic_file.hpp"
#include "calibration/util/input_error.hpp"
#include "calibration/util/number_text.hpp"
#include "calibration/util/sha256.hpp"

namespace bpmcal::calib {

namespace fs = std::filesystem;

namespace {

// An active parameter that ends within 0.5 % of the range's width of one end (coded +-0.995)
// sits at that end: the search wanted to go on, and its standard error, a symmetric
// curvature estimate, does not say how far. Named so the user widens the range or reads the
// value as a bound.
const char* range_end(double coded) {
  if (coded >= 0.995) return "upper";
  if (coded <= -0.995) return "lower";
  return nullptr;
}

std::string num(double v) { return std::isfinite(v) ? format_number(v) : std::string("nan"); }

// A model's best candidate on the pooled rocks (stage 4), NaN when it had none.
double model_best_pooled(const ValidationResult& v, int m) {
  double b = kNaN;
  for (const auto& c : v.candidates)
    if (c.model == m && !(c.pooled_objective >= b)) b = c.pooled_objective;
  return b;
}

// The spread an active parameter owes to the fixed ones: each fixed parameter's truth taken as
// uniform over its range (variance 1/3 in coded units), moving the active one by its screening
// dependence (ScreeningResult::dependence), the contributions independent. Natural units.
double fixed_range_error(const ScreeningResult& s, const std::vector<const CalibParameter*>& free,
                         std::size_t a, double value) {
  if (a >= s.dependence.size() || !s.active[a]) return kNaN;
  double var = 0.0;
  for (std::size_t j = 0; j < free.size() && j < s.dependence[a].size(); ++j) {
    const double d = s.dependence[a][j];
    var += d * d / 3.0;
  }
  return std::sqrt(var) * doe::natural_per_coded(free[a]->factor, value);
}

// The factor by which every sample (lab and virtual) would have to grow for a standard error
// `se` of a value `v` to shrink to 10 % / 1.96 of it (standard errors scale as 1 / sqrt(n)).
double rocks_factor_for_10_percent(double se, double v) {
  if (!(std::isfinite(se) && se > 0.0 && std::isfinite(v) && v != 0.0)) return kNaN;
  const double rel = 1.96 * se / std::abs(v) / 0.10;
  return rel * rel;
}

std::string utc_now(const char* format) {
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, format, std::gmtime(&now));
  return buf;
}

// The parameters as a `bpmcal spb --params` file.
std::string material_toml(const CalibrationSpec& spec, const SpbSetup& mp, const std::string& dataset_sha) {
  const SpbMaterial& m = mp.material;
  std::ostringstream os;
  os << "# Calibrated by bpmcal calibrate (" << spec.name << ") against " << spec.dataset.filename().string()
     << "\n# data set SHA-256 " << dataset_sha << "\n# Run: bpmcal spb --params material.toml --cluster ...\n\n";
  auto dist = [&](const engine::StrengthDistribution& d) {
    std::ostringstream s;
    using K = engine::StrengthDistribution::Kind;
    if (d.kind == K::constant) s << format_number(d.value);
    else
      s << "{ kind = \"truncated_normal\", mean = " << format_number(d.mean) << ", sd = " << format_number(d.sd)
        << ", low = " << format_number(d.low) << ", high = " << format_number(d.high) << " }";
    return s.str();
  };
  os << "[bond]\nkn = " << format_number(m.bond.kn) << "            # N/m3\nks = " << format_number(m.bond.ks)
     << "            # N/m3\nsigma_c = " << dist(m.formation.sigma_c) << "   # Pa\ntau_c = " << dist(m.formation.tau_c)
     << "   # Pa\n";
  if (m.formation.radius_mode == engine::BondFormationParams::RadiusMode::multiplier)
    os << "radius_multiplier = " << format_number(m.formation.radius_multiplier) << "   # -\n";
  else
    os << "radius = " << format_number(m.formation.radius_absolute) << "   # m\n";
  os << "contact_radius_factor = " << format_number(m.formation.contact_factor) << "\ndamping_ratio = "
     << format_number(m.bond.damping_ratio) << "\n\n";
  auto mat = [&](const char* name, const engine::Material& x) {
    os << "[" << name << "]\ndensity = " << format_number(x.density) << "   # kg/m3\nshear_modulus = "
       << format_number(x.shear_modulus) << "   # Pa\npoisson = " << format_number(x.poisson) << "\n\n";
  };
  mat("rock", m.rock);
  mat("steel", m.steel);
  auto inter = [&](const char* name, const engine::Interaction& x) {
    os << "[" << name << "]\nfriction = " << format_number(x.friction) << "\nrestitution = "
       << format_number(x.restitution) << "\nrolling_friction = " << format_number(x.rolling_friction) << "\n\n";
  };
  inter("rock_rock", m.rock_rock);
  inter("rock_steel", m.rock_steel);
  const SpbOptions& o = mp.options;
  os << "[test]\nspeed = " << format_number(o.press.speed) << "   # m/s\ncompression_limit = "
     << format_number(o.press.compression_limit) << "\ncontact_threshold_N = " << format_number(o.press.contact_threshold_N)
     << "\ndt_fraction = " << format_number(o.dt_fraction) << "\nmass_scale = " << format_number(o.mass_scale)
     << "   # density multiplier of the calibration's wave-speed rule (see calibration/calibrate/README.md)\n";
  return os.str();
}

// --- Stage 1: the measured data set, its checks and the campaign's identity. ---
struct CalibrationInputs {
  Dataset dataset;
  StrengthSample measured;
  DetectionOptions detection;
  std::string dataset_sha, campaign_sha;
};

// The calibration measures the lab's and the virtual rocks' records with one rule, the lab's:
// a twin's "lab" set is virtual, and labdata's rules for virtual curves (4v, 6v) would then
// measure the two sides differently from a real campaign. Those rules serve `data check` and
// `data stats` of a virtual set.
AnalysisOptions calibration_analysis_options(const DatasetInfo& info) {
  AnalysisOptions o = analysis_options_for(info);
  o.detection.virtual_curves = false;
  return o;
}

CalibrationInputs load_inputs(CalibrationSpec& spec) {
  CalibrationInputs in;
  in.dataset = read_dataset_folder(spec.dataset);
  const DatasetAnalysis an = analyse_dataset(in.dataset, calibration_analysis_options(in.dataset.info));
  if (an.errors > 0) {
    std::string first;
    for (const auto& p : an.problems)
      if (p.severity == Severity::error) {
        first = p.text();
        break;
      }
    throw InputError(spec.file, 0, "dataset",
                     spec.dataset.string() + " fails its checks (" + std::to_string(an.errors) +
                         " errors; first: " + first + "); fix it or leave the records out (bpmcal data check)");
  }
  in.measured = sample_of(an);
  if (in.measured.broken < 5)
    throw InputError(spec.file, 0, "dataset", "the data set has " + std::to_string(in.measured.broken) +
                                                  " broken rocks; a calibration needs at least 5");
  if (spec.heights_from_dataset) {
    spec.heights_m.clear();
    for (const auto& r : an.records)
      if (r.usable && std::isfinite(r.height_m)) spec.heights_m.push_back(r.height_m);
  }
  in.detection = calibration_analysis_options(in.dataset.info).detection;
  in.detection.compression_limit = spec.base_config.options.press.compression_limit;
  in.dataset_sha = io::sha256_tree(spec.dataset);
  // A campaign is the spec, the data set, the (pruned) templates and the program version: a
  // store made under any other is not resumed.
  std::string campaign_text = spec.text + "\n" + in.dataset_sha + "\n" + BPMCAL_VERSION + "\n";
  for (const auto& t : spec.templates) {
    char buf[96];
    for (std::size_t i = 0; i < t.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%a %a %a %a\n", t.positions[i].x(), t.positions[i].y(), t.positions[i].z(), t.radii[i]);
      campaign_text += buf;
    }
  }
  // The bed spec and its lab data set are part of the campaign too.
  if (spec.bed.enabled) campaign_text += spec.bed.spec.source_text + "\n" + spec.bed.dataset_sha256 + "\n";
  in.campaign_sha = io::sha256_hex(campaign_text);
  return in;
}

// --- Stage 2: the campaign folder and its store (rank 0 only). ---
struct Campaign {
  std::unique_ptr<CampaignStore> store;
  int tests_at_open = 0;
};

Campaign open_campaign(const CalibrationRunOptions& o, const std::string& campaign_sha, const MpiContext& mpi) {
  Campaign c;
  if (!mpi.root()) return c;
  if (o.force && !o.resume)
    for (const char* f : {"campaign.sqlite", "campaign.sqlite-wal", "campaign.sqlite-shm"}) fs::remove(o.out / f);
  fs::create_directories(o.out);
  c.store = std::make_unique<CampaignStore>(o.out / "campaign.sqlite", campaign_sha, o.resume);
  c.tests_at_open = c.store->test_count();
  return c;
}

// Progress on stderr (calibration_progress.hpp): a live line on a terminal, at most one line
// per 2 % of the work in a log. `done` counts every test run so far, stored ones included.
std::function<void(const ProgressInfo&)> progress_printer(const Evaluator& ev, std::shared_ptr<CalibrationProgress> pr) {
  return [&ev, pr](const ProgressInfo& p) {
    const std::string line = pr->update(ev.tests_accounted() + p.tests_done, p.best_objective, CalibrationProgress::Clock::now());
    if (line.empty()) return;
    std::fputs(line.c_str(), stderr);
    std::fflush(stderr);
  };
}

// The work's bound for the progress (calibration_progress.hpp), from the spec's numbers.
WorkBound work_bound(const CalibrationSpec& spec, const Evaluator& ev, const PosteriorStageOptions& po) {
  WorkBound w;
  w.tests = spec.tests;
  w.validation_tests = static_cast<long>(ev.validation_plan().size());
  w.prediction_tests = static_cast<long>(ev.prediction_plan().size());
  w.anchor_tests = po.enabled ? static_cast<long>(ev.anchor_plan().size()) : 0;
  w.models = std::max(1, spec.screening.models);
  w.candidates = spec.validation.candidates;
  w.free = static_cast<int>(spec.free_parameters().size());
  w.posterior_evaluations = po.enabled ? po.rounds * po.points_per_round : 0;
  w.per_model_budget = std::max(0, spec.budget - planned_design_evaluations(spec) + spec.fitting.lhs_runs);
  return w;
}

// The driver's side of the progress: each stage's name and the bound of what is left.
struct StageProgress {
  std::shared_ptr<CalibrationProgress> progress;  // null: --quiet or not rank 0
  WorkBound bound;
  void operator()(const Evaluator& ev, const std::string& name, long left) const {
    if (progress) progress->stage(name, ev.tests_accounted(), left);
  }
};

// --- Stage 3: screening, fitting and refinement per model, validation, the surface's minimum. ---
struct StageResults {
  ScreeningResult screened;               // with every model's sets
  std::vector<std::vector<bool>> models;  // the active sets fitted
  std::size_t chosen_model = 0;
  ScreeningResult screening;              // the chosen model's view of the screening
  FittingResult fitting;
  RefinementResult refinement;            // with the covariance at the result
  ValidationResult validation;
  SurfaceChoice chosen;                   // chosen.result is the result
  PredictionCheck prediction;             // the result on unseen rocks
};

StageResults run_stages(Evaluator& ev, const CalibrationSpec& spec, const StageProgress& progress) {
  StageResults s;
  s.screened = run_screening(ev, spec);
  // The models to fit: the screening's active set, and with [screening] models > 1 the
  // bootstrap's next most frequent sets, each with the budget the first has after screening.
  s.models = s.screened.models;
  if (s.models.empty()) s.models.push_back(s.screened.active);
  const int after_screening = ev.budget_left();
  WorkBound wb = progress.bound;
  wb.models = static_cast<int>(s.models.size());
  wb.per_model_budget = after_screening;
  progress(ev, "fitting", wb.after_fitting(0, after_screening));
  std::vector<FittingResult> fittings;
  std::vector<RefinementResult> refinements;
  for (std::size_t m = 0; m < s.models.size(); ++m) {
    if (m > 0) {
      ev.add_budget(after_screening - ev.budget_left());
      ev.planned += after_screening;
    }
    ev.fix_inactive(s.models[m]);  // the later stages, and the result, keep the others at their centre
    int active_count = 0;
    for (bool a : s.models[m]) active_count += a ? 1 : 0;
    const int reserve = refinement_evaluations(active_count, spec.refinement);
    fittings.push_back(run_fitting(ev, spec, screening_for_model(s.screened, m, spec), reserve));
    refinements.push_back(run_refinement(ev, spec, fittings.back().active));
    if (m + 1 < s.models.size()) progress(ev, "fitting", wb.after_fitting(static_cast<int>(m) + 1, after_screening));
  }
  progress(ev, "validation", wb.after_fitting(wb.models, 0));
  if (s.models.size() > 1) ev.planned += validation_runs(spec, static_cast<int>(s.models.size())) - validation_runs(spec);
  s.validation = run_validation(ev, spec, s.models);
  s.chosen_model = static_cast<std::size_t>(s.validation.chosen_model);
  s.screening = screening_for_model(s.screened, s.chosen_model, spec);
  s.fitting = fittings[s.chosen_model];
  s.refinement = refinements[s.chosen_model];
  // The result: the minimum of the planes through the chosen model's evaluations, run on both
  // plans (surface_minimum.hpp); the stage-4 choice when the surface cannot be used.
  progress(ev, "result", wb.after_validation());
  s.chosen = choose_by_surface(ev, spec, s.validation, s.models[s.chosen_model]);
  compute_covariance(ev, spec, s.chosen.result, s.refinement);
  progress(ev, "prediction", wb.after_result());
  s.prediction = run_prediction(ev, spec, s.chosen.result);
  progress(ev, "posterior", wb.after_prediction());
  return s;
}

// --- Stage 4: the result type, filled from the stages. ---
std::vector<ParameterResult> parameter_results(const CalibrationSpec& spec, const StageResults& s) {
  const auto free = spec.free_parameters();
  const EvaluationResult& best = s.chosen.result;
  const ScreeningResult& sc = s.screening;
  const RefinementResult& rf = s.refinement;
  std::vector<ParameterResult> out;
  for (std::size_t j = 0; j < free.size(); ++j) {
    ParameterResult p;
    p.name = free[j]->name;
    p.units = free[j]->factor.units;
    p.value = best.natural[j];
    p.coded = best.coded[j];
    p.low = free[j]->factor.low;
    p.high = free[j]->factor.high;
    p.scale = doe::scale_name(free[j]->factor.scale);
    p.active = sc.active[j];
    p.screening = sc.reason[j];
    for (std::size_t a = 0; a < rf.active.size(); ++a)
      if (rf.active[a] == static_cast<int>(j) && a < rf.se_natural.size()) {
        p.standard_error = rf.se_natural[a];
        p.identifiable = rf.identifiable[a];
      }
    // How many times the rocks (lab and virtual alike: every standard error of the targets
    // scales as 1 / sqrt(n)) would put the 95 % interval within +-10 %, the fixed ones known.
    p.rocks_factor = rocks_factor_for_10_percent(p.standard_error, p.value);
    const char* end = p.active ? range_end(p.coded) : nullptr;
    p.at_range_end = end ? end : "";
    if (p.active && j < sc.dependence.size()) {
      // The value holds with the fixed parameters at their centres: where it would be with each
      // one at an end of its range (ScreeningResult::dependence), and the spread that makes.
      p.dependence_known = true;
      p.fixed_range_error = fixed_range_error(sc, free, j, p.value);
      for (std::size_t f = 0; f < free.size(); ++f) {
        if (sc.active[f]) continue;
        const double d = sc.dependence[j][f];
        p.depends_on.push_back({free[f]->name, d, doe::to_natural(free[j]->factor, p.coded - d),
                                doe::to_natural(free[j]->factor, p.coded + d)});
      }
    }
    out.push_back(std::move(p));
  }
  return out;
}

void fill_correlation(const CalibrationSpec& spec, const RefinementResult& rf, CalibrationResult& r) {
  const auto free = spec.free_parameters();
  auto name_of_active = [&](int a) { return free[static_cast<std::size_t>(rf.active[static_cast<std::size_t>(a)])]->name; };
  for (int a : rf.active) r.correlation_parameters.push_back(free[static_cast<std::size_t>(a)]->name);
  r.correlation = rf.correlation;
  r.correlation_note = rf.note;
  // Strongly correlated pairs: the combination a x b^exponent the data fix (parameter_ridge.hpp).
  for (const auto& g : rf.ridges)
    r.ridges.push_back({name_of_active(g.a), name_of_active(g.b), g.correlation, g.exponent, g.value, g.relative_se,
                        g.relative_se_a, g.relative_se_b});
}

ScreeningSummary screening_summary(const CalibrationSpec& spec, const StageResults& s) {
  const auto free = spec.free_parameters();
  const ScreeningResult& sc = s.screening;
  ScreeningSummary out;
  out.ran = sc.ran;
  out.design = sc.design_label;
  for (const auto& r : sc.responses) {
    ResponseSummary x{r.name, r.margin, r.substituted, "", {}};
    if (r.substituted > 0) x.substituted_by = r.substituted_from_model ? "main-effects model" : "mean of the observed runs";
    for (std::size_t j = 0; j < free.size(); ++j) x.main_effects.emplace_back(free[j]->name, r.main_effect[j]);
    out.responses.push_back(std::move(x));
  }
  // The decision: each parameter's effect on the weighted residuals, and the part of it the
  // parameters chosen before it (or, if fixed, all chosen) do not explain.
  out.min_effect = spec.screening.min_effect;
  for (std::size_t j = 0; j < sc.total_effect.size() && j < free.size(); ++j)
    out.weighted_effects.push_back({free[j]->name, sc.total_effect[j], sc.unique_effect[j], static_cast<bool>(sc.active[j]),
                                    j < sc.bootstrap_fraction.size() ? sc.bootstrap_fraction[j] : kNaN});
  out.bootstrap_resamples = sc.bootstrap_resamples;
  for (const auto& [set, n] : sc.bootstrap_sets) {
    std::vector<std::string> names;
    for (int j : set) names.push_back(free[static_cast<std::size_t>(j)]->name);
    out.bootstrap_sets.emplace_back(names, static_cast<double>(n) / std::max(1, sc.bootstrap_resamples));
  }
  return out;
}

FittingSummary fitting_summary(const CalibrationSpec& spec, const FittingResult& f) {
  const auto free = spec.free_parameters();
  FittingSummary out;
  out.present = true;
  out.direct_search = f.direct;
  out.min_r2 = spec.fitting.min_r2;
  out.note = f.note;
  for (int a : f.active) out.active.push_back(free[static_cast<std::size_t>(a)]->name);
  for (const auto& r : f.rounds)
    out.rounds.push_back({r.iteration, r.method, r.radius, r.predicted, r.achieved, r.seq, r.improved});
  for (const auto& m : f.models) {
    SurrogateSummary sm{m.target, m.r2, m.r2_pred, m.points, m.order, {}};
    for (std::size_t c = 0; c < m.terms.size(); ++c) {
      SurrogateTerm t;
      t.label = m.terms[c];
      t.coef = m.coef[c];
      t.powers.assign(out.active.size(), 0);
      for (std::size_t j = 0; j < t.powers.size() && c < m.powers.size() && j < m.powers[c].size(); ++j) t.powers[j] = m.powers[c][j];
      sm.terms.push_back(std::move(t));
    }
    out.surrogates.push_back(std::move(sm));
  }
  return out;
}

ValidationSummary validation_summary(const CalibrationSpec& spec, const StageResults& s) {
  const auto free = spec.free_parameters();
  const ValidationResult& v = s.validation;
  const SurfaceMinimum& surface = s.chosen.surface;
  ValidationSummary out;
  out.present = true;
  out.ran = v.ran;
  out.tests_per_candidate = v.tests;
  for (const auto& c : v.candidates)
    out.candidates.push_back({c.seq, c.stage, c.plan_objective, c.validation_objective, c.pooled_objective, c.chosen, c.model});
  SurfaceSummary& su = out.surface;
  su.present = true;
  su.enabled = spec.validation.surface;
  su.computed = surface.ok;
  su.used = s.chosen.used;
  su.reason = surface.reason;
  su.points = surface.points;
  su.tie_break = spec.validation.surface_tie_break;
  su.scatter_log = surface.scatter;
  su.scatter_objective = surface.scatter_objective;
  su.predicted_objective = surface.predicted_objective;
  su.candidate_predicted_objective = surface.start_predicted_objective;
  su.pooled_objective = s.chosen.pooled_objective;
  su.candidate_evaluation = v.chosen.seq;
  su.candidate_pooled_objective = v.ran ? v.chosen.objective : kNaN;
  // The models fitted ([screening] models): each one's active set, how often the bootstrap
  // chose it, and its best candidate on the pooled rocks.
  for (std::size_t m = 0; m < s.models.size(); ++m) {
    ModelSummary ms;
    for (std::size_t j = 0; j < s.models[m].size(); ++j)
      if (s.models[m][j]) ms.active.push_back(free[j]->name);
    ms.bootstrap_fraction = m < s.screened.model_fraction.size() ? s.screened.model_fraction[m] : kNaN;
    ms.best_pooled_objective = model_best_pooled(v, static_cast<int>(m));
    ms.chosen = m == s.chosen_model;
    out.models.push_back(std::move(ms));
  }
  return out;
}

RefinementSummary refinement_summary(const CalibrationSpec& spec, const RefinementResult& rf) {
  const auto free = spec.free_parameters();
  auto named = [&](const std::vector<double>& v) {
    std::vector<NamedValue> out;
    for (std::size_t a = 0; a < rf.active.size() && a < v.size(); ++a)
      out.push_back({free[static_cast<std::size_t>(rf.active[a])]->name, v[a]});
    return out;
  };
  RefinementSummary out;
  out.present = true;
  out.ran = rf.ran;
  out.summary = rf.summary;
  out.start_objective = rf.start_objective;
  out.end_objective = rf.end_objective;
  out.covariance = rf.covariance_ok;
  out.jacobian_method = rf.jacobian;
  out.jacobian_points = rf.jacobian_points;
  out.jacobian_radius = rf.jacobian_radius;
  out.jacobian_radius_requested = spec.refinement.jacobian_radius;
  out.jacobian_scatter = rf.jitter;
  out.central_standard_errors = named(rf.se_natural_central);
  out.region_points = rf.region_points;
  out.near_standard_errors = named(rf.se_natural_near);
  out.region_standard_errors = named(rf.se_natural_region);
  return out;
}

// The posterior stage's result in the result type's terms (names instead of indices).
PosteriorSection posterior_section(const CalibrationSpec& spec, const PosteriorStageResult& p) {
  const auto free = spec.free_parameters();
  auto rows = [](const Eigen::MatrixXd& m) {
    std::vector<std::vector<double>> v(static_cast<std::size_t>(m.rows()));
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      for (Eigen::Index j = 0; j < m.cols(); ++j) v[static_cast<std::size_t>(i)].push_back(m(i, j));
    return v;
  };
  PosteriorSection out;
  out.present = true;
  out.ran = p.ran;
  out.message = p.message;
  for (const auto& e : p.emulators)
    out.emulators.push_back({e.target, e.points, e.predicted_r2, e.interior_points, e.interior_predicted_r2, e.independent_noise});
  for (std::size_t j = 0; j < p.summary.parameters.size() && j < free.size(); ++j) {
    const ParameterSummary& q = p.summary.parameters[j];
    out.parameters.push_back({q.name, free[j]->factor.units, q.median, q.lower95, q.upper95, q.prior_fraction, q.not_identified});
  }
  out.correlation = rows(p.summary.correlation);
  for (const auto& d : p.summary.directions) {
    PosteriorDirection x{d.text, {}, d.relative_half_width95, d.prior_fraction, d.not_identified};
    for (std::size_t i = 0; i < p.summary.log_parameters.size() && static_cast<Eigen::Index>(i) < d.exponents_scaled.size(); ++i)
      x.exponents.push_back({free[static_cast<std::size_t>(p.summary.log_parameters[i])]->name, d.exponents_scaled(static_cast<Eigen::Index>(i))});
    out.directions.push_back(std::move(x));
  }
  out.information_targets = p.targets;
  out.sensitivity = rows(p.information.sensitivity);
  out.variance_reduction = rows(p.information.variance_reduction);
  out.samples = p.samples;
  out.added_evaluations = p.added_evaluations;
  out.anchor_tests = p.anchor_tests;
  for (const auto& a : p.anchor)
    out.anchor.push_back({a.target, a.used, a.batch_ln, a.fresh_ln, a.fresh_se_ln, a.prior_se, a.offset, a.offset_se});
  out.acceptance_rate = p.acceptance_rate;
  out.max_r_hat = p.max_r_hat;
  out.floor_max_r_hat = p.floor_max_r_hat;
  for (const auto& c : p.summary.combinations) {
    if (!c.ok) continue;
    PosteriorCombination x{c.label, c.text, {}, {}, c.median, c.lower95, c.upper95, c.relative_half_width95};
    for (const auto& f : p.floor)
      if (f.ok && f.label == c.label) x.lab_floor_half_width95 = f.relative_half_width95;
    for (std::size_t i = 0; i < c.names.size(); ++i) {
      x.exponents.push_back({c.names[i], c.exponents(static_cast<Eigen::Index>(i))});
      if (c.linear[i]) x.linear.push_back(c.names[i]);
    }
    out.combinations.push_back(std::move(x));
  }
  for (std::size_t j = 0; j < free.size() && static_cast<Eigen::Index>(j) < p.r_hat.size(); ++j) {
    out.r_hat.push_back({free[j]->name, p.r_hat(static_cast<Eigen::Index>(j))});
    out.effective_sample_size.push_back({free[j]->name, p.ess(static_cast<Eigen::Index>(j))});
  }
  out.min_effective_sample_size = p.min_ess;
  return out;
}

// The bed targets' measured and simulated curves at the best set (the report's figures).
BedResultSection bed_section(const CalibrationSpec& spec, const BedComparison& best_bed, bool wrote_bed) {
  const BedMeasured& bm = spec.bed.measured;
  BedResultSection b;
  b.spec = spec.bed.spec_file.string();
  b.dataset = spec.bed.dataset.string();
  b.dataset_sha256 = spec.bed.dataset_sha256;
  b.record = bm.record;
  b.best_dir = wrote_bed ? "best_bed" : "";
  b.energy_J_kg = bm.energy_J_kg;
  b.measured_t10_percent = bm.t10_percent;
  b.simulated_t10_percent = best_bed.t10_percent;
  b.energy_reached = best_bed.energy_reached;
  b.simulated_energy_J_kg = best_bed.specific_energy_J_kg;
  b.t10_reference_mm = 1e3 * bm.t10_reference_m;
  b.force_distance = best_bed.force_distance;
  b.product_distance = best_bed.product_distance;
  b.broken_bonds = best_bed.broken_bonds;
  b.bonds = best_bed.bonds;
  b.strains = bm.strains;
  b.measured_force_N = bm.force_N;
  b.simulated_force_N = best_bed.force_N;
  for (double x : bm.sieve_m) b.sieves_mm.push_back(1e3 * x);
  b.measured_passing_percent = bm.passing_percent;
  b.simulated_passing_percent = best_bed.passing_percent;
  return b;
}

struct RunFacts {
  const CalibrationInputs& in;
  const Evaluator& ev;
  const MpiContext& mpi;
  int tests_at_open = 0;
  double wall_s = 0;
};

CalibrationProvenance provenance_of(const CalibrationSpec& spec, const RunFacts& f, const ValidationResult& v) {
  CalibrationProvenance p;
  p.dataset = spec.dataset.string();
  p.dataset_name = f.in.dataset.info.name;
  p.dataset_sha256 = f.in.dataset_sha;
  p.spec_file = spec.file;
  p.spec_sha256 = io::sha256_hex(spec.text);
  p.spec_text = spec.text;
  p.bpmcal_version = BPMCAL_VERSION;
  p.seed = std::to_string(spec.seed);
  p.tests_per_evaluation = spec.tests;
  p.validation_seed = v.ran ? std::to_string(v.seed) : std::string();
  p.validation_tests_per_candidate = v.tests;
  p.validation_evaluations = f.ev.validation_evaluations();
  for (const auto& t : spec.templates) p.templates += (p.templates.empty() ? "" : ", ") + t.name;
  p.evaluations = static_cast<int>(f.ev.history().size());
  p.virtual_tests_simulated = f.ev.simulated_tests();
  p.bed_tests_simulated = f.ev.simulated_beds();
  p.tests_in_store_at_start = f.tests_at_open;
  p.ranks = f.mpi.size();
  p.run_time_s = f.wall_s;
  p.date = utc_now("%Y-%m-%d");
  return p;
}

CalibrationResult make_result(const CalibrationSpec& spec, const RunFacts& f, const StageResults& s, const SpbSetup& mp,
                              const PosteriorStageResult& posterior) {
  const EvaluationResult& best = s.chosen.result;
  CalibrationResult r;
  r.name = spec.name;
  r.description = spec.description;
  r.provenance = provenance_of(spec, f, s.validation);
  r.parameters = parameter_results(spec, s);
  for (const auto& p : spec.parameters)
    if (p.fixed) r.fixed.push_back({p.name, p.value});
  r.mass_scale = mp.options.mass_scale;
  fill_correlation(spec, s.refinement, r);
  for (const auto& t : best.targets.rows)
    r.targets.push_back({t.kind, target_name(t.kind), target_units(t.kind), t.weight, t.measured, t.achieved, t.residual, t.se});
  r.objective = best.objective;
  r.best_evaluation = best.seq;
  r.best_stage = best.stage;
  r.tests_behind_targets = static_cast<int>(best.outcomes.size());
  r.screening = screening_summary(spec, s);
  r.fitting = fitting_summary(spec, s.fitting);
  r.validation = validation_summary(spec, s);
  r.refinement = refinement_summary(spec, s.refinement);
  r.posterior = posterior_section(spec, posterior);
  r.prediction = s.prediction;
  for (const auto& e : f.ev.history()) r.history.push_back({e.seq, e.stage, e.objective, e.natural});
  return r;
}

// --- Stage 5: the outputs (rank 0). ---
// One convention in every column (issue 28): SI, the unit written out in the header
// (history_column: "kn_N_per_m3", "sigma_c_Pa"); dimensionless ratios "_1"; shares of a whole
// (compression at breakage, t10) as fractions, "_fraction", never per cent.
std::string history_csv(const CalibrationSpec& spec, const Evaluator& ev) {
  std::ostringstream cs;
  cs << "evaluation,stage,objective_1";
  for (const auto* p : spec.free_parameters()) cs << "," << history_column(p->name, p->factor.units);
  std::vector<double> scale;
  for (const auto& t : spec.targets) {
    const bool fraction = t.kind == TargetKind::median_compression || t.kind == TargetKind::bed_t10;
    cs << "," << (fraction ? std::string(target_name(t.kind)) + "_fraction" : history_column(target_name(t.kind), target_units(t.kind)));
    scale.push_back(t.kind == TargetKind::bed_t10 ? 0.01 : 1.0);  // t10 is computed in %
  }
  cs << ",mass_scale_1\n";
  for (const auto& e : ev.history()) {
    cs << e.seq << "," << e.stage << "," << num(e.objective);
    for (double v : e.natural) cs << "," << num(v);
    for (std::size_t k = 0; k < e.targets.rows.size(); ++k)
      cs << "," << num(e.targets.rows[k].achieved * (k < scale.size() ? scale[k] : 1.0));
    cs << "," << num(e.mass_scale) << "\n";
  }
  return cs.str();
}

// best_bed/: the best set's bed test again with its full record, in the `bpmcal bed` output
// layout (the report draws it against the lab record); its comparison must equal the stored one.
BedComparison write_best_bed(const CalibrationSpec& spec, const CalibrationRunOptions& o, const SpbSetup& mp,
                             const EvaluationResult& best, int threads, int& mismatched) {
  const BedTargetResult b = run_calibration_bed(spec.bed, mp, threads);
  const BedComparison again = compare_bed(spec.bed.measured, b);
  auto same = [](double a, double c) { return a == c || (std::isnan(a) && std::isnan(c)); };
  if (!same(again.force_distance, best.bed.force_distance) || !same(again.product_distance, best.bed.product_distance) ||
      !same(again.t10_percent, best.bed.t10_percent))
    ++mismatched;
  BedSpec bs = spec.bed.spec;
  bs.material = mp.material;
  bs.material_file = (o.out / "material.toml").string();
  bs.options = spec.bed.setup().options;
  bs.options.mass_scale = mp.options.mass_scale;
  bs.options.snapshots = 0;
  io::StagingDir stage(o.out / "best_bed");
  write_bed_output(bs, b.run, stage.path());
  stage.commit();
  return again;
}

// best/: the best set's virtual tests with full records, through the batch runner (the same
// tests, so the same outcomes: checked).
void write_best(const Evaluator& ev, const CalibrationRunOptions& o, const SpbSetup& mp, const EvaluationResult& best,
                const DetectionOptions& detection, int threads, int& mismatched) {
  BatchPlan plan = ev.batch_plan();
  plan.id_prefix = "v";
  const BatchResult br = run_batch(plan, mp.material, mp.options, threads);
  for (std::size_t t = 0; t < br.results.size(); ++t) {
    const TestOutcome again = outcome_of(br.results[t], detection);
    const TestOutcome& stored = best.outcomes[t];
    if (!(again.critical_force_N == stored.critical_force_N ||
          (std::isnan(again.critical_force_N) && std::isnan(stored.critical_force_N))))
      ++mismatched;
  }
  write_batch(br, plan, mp.material, mp.options, o.out / "best", true);
}

// The library record: the calibrated material, self-contained (templates embedded).
CalibratedMaterial library_record(const CalibrationSpec& spec, const CalibrationResult& r, const CalibrationInputs& in,
                                  const Evaluator& ev, const SpbSetup& mp) {
  SpbConfig cfg = spec.base_config;
  cfg.material = mp.material;
  cfg.options = mp.options;
  cfg.plan = ev.batch_plan();
  // The templates' provenance: the spec's files (line up with plan.templates, as read).
  cfg.cluster_files.clear();
  for (const auto& f : spec.clusters) cfg.cluster_files.push_back(f.lexically_normal().generic_string());
  CalibratedMaterial cm = material_from_config(spec.name, cfg);
  cm.description = spec.description;
  cm.rock_description = in.dataset.info.rock;
  cm.status = "calibrated";
  cm.provenance.dataset_name = in.dataset.info.name;
  cm.provenance.dataset_path = spec.dataset.string();
  cm.provenance.dataset_sha256 = in.dataset_sha;
  cm.provenance.calibration_spec = spec.text;
  cm.provenance.design_summary = r.screening.design;
  for (const auto& e : r.history) cm.provenance.objective_history.push_back({e.evaluation, e.stage, e.objective});
  cm.provenance.bpmcal_version = BPMCAL_VERSION;
  cm.provenance.date = utc_now("%Y-%m-%dT%H:%M:%SZ");
  cm.provenance.seeds = {{"plan", spec.seed}};
  if (r.validation.ran) cm.provenance.seeds.push_back({"validation", std::stoull(r.provenance.validation_seed)});
  const std::size_t kf = r.parameters.size();
  for (const auto& p : r.parameters) cm.parameters.push_back({p.name, p.units, p.value, p.standard_error});
  if (r.refinement.covariance) {
    // Parameters fixed by screening carry no uncertainty: zero correlation with the others.
    std::vector<int> slot(kf, -1);
    for (std::size_t a = 0; a < r.correlation_parameters.size(); ++a)
      for (std::size_t j = 0; j < kf; ++j)
        if (r.parameters[j].name == r.correlation_parameters[a]) slot[j] = static_cast<int>(a);
    cm.correlation.assign(kf, std::vector<double>(kf, 0.0));
    for (std::size_t i = 0; i < kf; ++i) {
      cm.correlation[i][i] = 1.0;
      for (std::size_t j = 0; j < kf; ++j)
        if (slot[i] >= 0 && slot[j] >= 0)
          cm.correlation[i][j] = r.correlation[static_cast<std::size_t>(slot[i])][static_cast<std::size_t>(slot[j])];
    }
  }
  for (const auto& t : r.targets) cm.targets.push_back({t.name, t.units, t.measured, t.achieved});
  if (r.posterior.ran && r.posterior.samples > 0) {
    cm.posterior.samples = r.posterior.samples;
    cm.posterior.max_r_hat = r.posterior.max_r_hat;
    for (const auto& q : r.posterior.parameters) cm.posterior.parameters.push_back({q.name, q.units, q.median, q.lower95, q.upper95, !q.not_identified});
    for (const auto& c : r.posterior.combinations)
      cm.posterior.combinations.push_back({c.label, c.text, c.median, c.lower95, c.upper95, c.relative_half_width95, c.lab_floor_half_width95});
  }
  if (!spec.heights_m.empty()) {
    cm.validity.height_min_m = *std::min_element(spec.heights_m.begin(), spec.heights_m.end());
    cm.validity.height_max_m = *std::max_element(spec.heights_m.begin(), spec.heights_m.end());
  }
  // The quasi-static check halves the speed: the record holds for that range.
  cm.validity.plate_speed_min_m_s = 0.5 * mp.options.press.speed;
  cm.validity.plate_speed_max_m_s = mp.options.press.speed;
  return cm;
}

void print_start(const CalibrationSpec& spec, const CalibrationInputs& in, const Campaign& c, const MpiContext& mpi,
                 int threads, std::ostream& out) {
  out << "bpmcal calibrate: " << spec.name << " against " << spec.dataset.string() << " (" << in.measured.n << " rocks, "
      << in.measured.broken << " broken)\n  " << spec.free_parameters().size() << " free parameters, " << spec.tests
      << " virtual tests per evaluation, budget " << spec.budget << " evaluations, " << mpi.size() << " rank(s) x "
      << (threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency())) << " thread(s)"
      << (c.store && c.store->resumed() ? ", resuming (" + std::to_string(c.tests_at_open) + " tests in the store)" : "")
      << "\n";
  out.flush();
}

}  // namespace

int run_calibration(CalibrationSpec spec, const CalibrationRunOptions& o, const MpiContext& mpi, std::ostream& out) {
  const auto t0 = std::chrono::steady_clock::now();
  const CalibrationInputs in = load_inputs(spec);
  Campaign campaign = open_campaign(o, in.campaign_sha, mpi);
  if (mpi.any(false)) return 1;

  const int threads = o.threads > 0 ? o.threads : spec.threads;
  Evaluator ev(spec, in.measured, in.detection, campaign.store.get(), mpi, threads);
  const int k = static_cast<int>(spec.free_parameters().size());
  // Planned: the design, the fitting rounds and the refinement's reserve, within the budget.
  ev.planned = std::min(spec.budget, planned_design_evaluations(spec) + spec.fitting.max_iterations +
                                         refinement_evaluations(k, spec.refinement)) +
               validation_runs(spec);
  PosteriorStageOptions posterior_options;
  posterior_options.enabled = spec.posterior.enabled;
  posterior_options.rounds = spec.posterior.rounds;
  posterior_options.points_per_round = spec.posterior.points_per_round;
  posterior_options.seed = spec.seed;
  StageProgress progress;
  progress.bound = work_bound(spec, ev, posterior_options);
  if (!o.quiet && mpi.root()) {
    progress.progress = std::make_shared<CalibrationProgress>(
        isatty(2) != 0, progress.bound.at_start(spec.budget, planned_design_evaluations(spec) - spec.fitting.lhs_runs), t0);
    ev.progress = progress_printer(ev, progress.progress);
    print_start(spec, in, campaign, mpi, threads, out);
  }

  const StageResults stages = run_stages(ev, spec, progress);
  const PosteriorStageResult posterior = run_posterior(ev, spec, posterior_options, &stages.chosen.result);
  if (progress.progress) {
    std::fputs(progress.progress->finish(ev.tests_accounted(), CalibrationProgress::Clock::now()).c_str(), stderr);
    std::fflush(stderr);
  }
  const EvaluationResult& best = stages.chosen.result;
  const SpbSetup mp = ev.material_of(best.coded);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!mpi.root()) return 0;

  CalibrationResult result = make_result(spec, RunFacts{in, ev, mpi, campaign.tests_at_open, wall}, stages, mp, posterior);
  io::write_file_atomic(o.out / "history.csv", history_csv(spec, ev));
  io::write_file_atomic(o.out / "material.toml", material_toml(spec, mp, in.dataset_sha));
  const bool write_bed = spec.bed.enabled && o.write_best;
  if (spec.bed.enabled)
    result.bed = bed_section(spec, write_bed ? write_best_bed(spec, o, mp, best, threads, result.best_mismatches) : best.bed,
                             write_bed);
  if (o.write_best) write_best(ev, o, mp, best, in.detection, threads, result.best_mismatches);
  write_calibration_json(o.out / "calibration.json", result);
  const CalibratedMaterial record = library_record(spec, result, in, ev, mp);
  io::write_file_atomic(o.out / (spec.name + ".toml"), material_record_text(record));
  if (!o.library.empty()) add_material(Library(Library::resolve_root(o.library)), record, true);

  print_full_report(result, out);
  out << "wrote " << o.out.string() << " (" << spec.name << ".toml library record, calibration.json, material.toml, "
      << "history.csv, " << (o.write_best ? "best/, " : "") << (write_bed ? "best_bed/, " : "") << "campaign.sqlite)";
  if (!o.library.empty()) out << "; added " << spec.name << " to the library " << Library::resolve_root(o.library).string();
  out << "\n";
  return 0;
}

}  // namespace bpmcal::calib
