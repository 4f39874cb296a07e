#include "calibration/calibrate/calibration_run.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iomanip>
#include <sstream>
#include <thread>

#include "calibration/calibrate/evaluator.hpp"
#include "calibration/calibrate/refinement.hpp"
#include "calibration/calibrate/screening.hpp"
#include "calibration/calibrate/surface_minimum.hpp"
#include "calibration/calibrate/surrogate_search.hpp"
#include "calibration/calibrate/validation.hpp"
#include "calibration/util/input_error.hpp"
#include "calibration/protocols/bed_output.hpp"
#include "calibration/util/atomic_file.hpp"
#include "calibration/util/sha256.hpp"
#include "calibration/labdata/dataset_checks.hpp"
#include "calibration/labdata/dataset_folder.hpp"
#include "calibration/util/json_writer.hpp"
#include "calibration/util/number_text.hpp"
#include "calibration/library/material_library.hpp"
#include "calibration/library/material_record.hpp"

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
std::string fmt4(double v) { return format_significant(v, 4); }

// The factor by which every sample (lab and virtual) would have to grow for a standard error
// `se` of a value `v` to shrink to 10 % / 1.96 of it (standard errors scale as 1 / sqrt(n)).
double rocks_factor_for_10_percent(double se, double v) {
  if (!(std::isfinite(se) && se > 0.0 && std::isfinite(v) && v != 0.0)) return kNaN;
  const double rel = 1.96 * se / std::abs(v) / 0.10;
  return rel * rel;
}

std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  else std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  return buf;
}

// Display scale of a target value: MPa for strengths, % for the compression ratio.
struct Shown {
  double factor;
  const char* unit;
};
Shown shown(TargetKind k) {
  switch (k) {
    case TargetKind::mean_strength:
    case TargetKind::weibull_scale: return {1e-6, "MPa"};
    case TargetKind::median_compression: return {100.0, "%"};
    case TargetKind::median_stiffness: return {1e-3, "N/mm"};
    case TargetKind::strength_distance:
    case TargetKind::compression_distance: return {1.0, "-"};
    case TargetKind::weibull_modulus: return {1.0, "-"};
    case TargetKind::bed_force_curve:
    case TargetKind::bed_product_curve: return {1.0, "-"};
    case TargetKind::bed_t10: return {1.0, "%"};
  }
  return {1.0, ""};
}

// The parameters as a `bpmcal spb --params` file.
std::string material_toml(const CalibrationSpec& spec, const MaterialPoint& mp, const std::string& dataset_sha) {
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

}  // namespace

int run_calibration(CalibrationSpec spec, const CalibrationRunOptions& o, const MpiContext& mpi, std::ostream& out) {
  const auto t0 = std::chrono::steady_clock::now();
  // --- The measured data set: read, check, its targets. ---
  const Dataset ds = read_dataset_folder(spec.dataset);
  const DatasetAnalysis an = analyse_dataset(ds, analysis_options_for(ds.info));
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
  const StrengthSample measured = sample_of(an);
  if (measured.broken < 5)
    throw InputError(spec.file, 0, "dataset", "the data set has " + std::to_string(measured.broken) +
                                                  " broken rocks; a calibration needs at least 5");
  if (spec.heights_from_dataset) {
    spec.heights_m.clear();
    for (const auto& r : an.records)
      if (r.usable && std::isfinite(r.height_m)) spec.heights_m.push_back(r.height_m);
  }
  DetectionOptions detection = analysis_options_for(ds.info).detection;
  detection.compression_limit = spec.base_config.options.press.compression_limit;
  const std::string dataset_sha = io::sha256_tree(spec.dataset);
  // A campaign is the spec, the data set, the (pruned) templates and the program version: a
  // store made under any other is not resumed.
  std::string campaign_text = spec.text + "\n" + dataset_sha + "\n" + BPMCAL_VERSION + "\n";
  for (const auto& t : spec.templates) {
    char buf[96];
    for (std::size_t i = 0; i < t.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%a %a %a %a\n", t.x[i].x(), t.x[i].y(), t.x[i].z(), t.r[i]);
      campaign_text += buf;
    }
  }
  // The bed spec and its lab data set are part of the campaign too.
  if (spec.bed.enabled) campaign_text += spec.bed.spec.source_text + "\n" + spec.bed.dataset_sha256 + "\n";
  const std::string spec_sha = io::sha256_hex(campaign_text);

  // --- The campaign folder and its store (rank 0). ---
  const fs::path store_file = o.out / "campaign.sqlite";
  std::unique_ptr<CampaignStore> store;
  int tests_at_open = 0;
  if (mpi.root()) {
    if (o.force && !o.resume) {
      for (const char* f : {"campaign.sqlite", "campaign.sqlite-wal", "campaign.sqlite-shm"}) fs::remove(o.out / f);
    }
    fs::create_directories(o.out);
    store = std::make_unique<CampaignStore>(store_file, spec_sha, o.resume);
    tests_at_open = store->test_count();
  }
  if (mpi.any(false)) return 1;

  const int threads = o.threads > 0 ? o.threads : spec.threads;
  Evaluator ev(spec, measured, detection, store.get(), mpi, threads);
  const int k = static_cast<int>(spec.free_parameters().size());
  // Planned: the design, the fitting rounds and the refinement's reserve, within the budget.
  ev.planned = std::min(spec.budget, planned_design_evaluations(spec) + spec.fitting.max_iterations +
                                         refinement_evaluations(k, spec.refinement)) +
               validation_runs(spec);

  // Progress: stage, evaluations, tests, best objective, ETA from the simulated tests' pace.
  const bool tty = isatty(2);
  int tests_at_start = 0;
  auto last_print = std::chrono::steady_clock::now() - std::chrono::seconds(10);
  if (!o.quiet && mpi.root()) {
    ev.progress = [&](const ProgressInfo& p) {
      const auto now = std::chrono::steady_clock::now();
      if (!tty && p.tests_done != p.tests_in_evaluation) return;
      if (tty && now - last_print < std::chrono::milliseconds(250) && p.tests_done != p.tests_in_evaluation) return;
      last_print = now;
      const double elapsed = std::chrono::duration<double>(now - t0).count();
      const int done_tests = ev.simulated_tests() - tests_at_start + p.tests_done;
      const double per_test = done_tests > 0 ? elapsed / done_tests : NAN;
      const double left_tests =
          static_cast<double>(std::max(0, std::max(p.evaluations_planned, p.evaluations_done + 1) - p.evaluations_done) * p.tests_in_evaluation -
                              p.tests_done);
      const int planned_now = std::max(p.evaluations_planned, p.evaluations_done + 1);
      const int width = 24;
      const double frac = std::min(1.0, (p.evaluations_done + static_cast<double>(p.tests_done) / p.tests_in_evaluation) /
                                            planned_now);
      std::string bar(static_cast<std::size_t>(width), ' ');
      for (int i = 0; i < static_cast<int>(frac * width); ++i) bar[static_cast<std::size_t>(i)] = '#';
      char line[256], best[32] = "-";
      if (std::isfinite(p.best_objective)) std::snprintf(best, sizeof best, "%.4g", p.best_objective);
      std::snprintf(line, sizeof line, "%s[%s] %-14s run %d/%d  tests %2d/%d  best %s  ETA %s", tty ? "\r" : "",
                    bar.c_str(), p.stage.c_str(), p.evaluations_done + 1, planned_now, p.tests_done,
                    p.tests_in_evaluation, best,
                    duration_text(per_test * left_tests).c_str());
      std::fprintf(stderr, "%s%s", line, tty ? "\033[K" : "\n");
      std::fflush(stderr);
    };
  }
  if (mpi.root() && !o.quiet) {
    out << "bpmcal calibrate: " << spec.name << " against " << spec.dataset.string() << " (" << measured.n
        << " rocks, " << measured.broken << " broken)\n  " << k << " free parameters, " << spec.tests
        << " virtual tests per evaluation, budget " << spec.budget << " evaluations, " << mpi.size() << " rank(s) x "
        << (threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency())) << " thread(s)"
        << (store && store->resumed() ? ", resuming (" + std::to_string(tests_at_open) + " tests in the store)" : "")
        << "\n";
    out.flush();
  }

  // --- The stages. ---
  const ScreeningResult screened = run_screening(ev, spec);
  // The models to fit: the screening's active set, and with [screening] models > 1 the
  // bootstrap's next most frequent sets, each with the budget the first has after screening.
  std::vector<std::vector<bool>> models = screened.models;
  if (models.empty()) models.push_back(screened.active);
  const int after_screening = ev.budget_left();
  std::vector<FittingResult> fittings;
  std::vector<RefinementResult> refinements;
  for (std::size_t m = 0; m < models.size(); ++m) {
    if (m > 0) {
      ev.add_budget(after_screening - ev.budget_left());
      ev.planned += after_screening;
    }
    ev.fix_inactive(models[m]);  // the later stages, and the result, keep the others at their centre
    int active_count = 0;
    for (bool a : models[m]) active_count += a ? 1 : 0;
    const int reserve = refinement_evaluations(active_count, spec.refinement);
    fittings.push_back(run_fitting(ev, spec, screening_for_model(screened, m, spec), reserve));
    refinements.push_back(run_refinement(ev, spec, fittings.back().active));
  }
  if (models.size() > 1) ev.planned += validation_runs(spec, static_cast<int>(models.size())) - validation_runs(spec);
  const ValidationResult validation = run_validation(ev, spec, models);
  const std::size_t chosen_model = static_cast<std::size_t>(validation.chosen_model);
  const ScreeningResult screening = screening_for_model(screened, chosen_model, spec);
  const FittingResult& fitting = fittings[chosen_model];
  RefinementResult refinement = refinements[chosen_model];
  // The result: the minimum of the planes through the chosen model's evaluations, run on both
  // plans (surface_minimum.hpp); the stage-4 choice when the surface cannot be used.
  const SurfaceChoice chosen = choose_by_surface(ev, spec, validation, models[chosen_model]);
  const SurfaceMinimum& surface = chosen.surface;
  const bool surface_used = chosen.used;
  const double surface_pooled = chosen.pooled_objective;
  const EvaluationResult& best = chosen.result;
  compute_covariance(ev, spec, best, refinement);
  if (!o.quiet && mpi.root() && tty) std::fprintf(stderr, "\n");

  const MaterialPoint mp = ev.material_of(best.coded);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!mpi.root()) return 0;

  // --- Outputs. ---
  const auto free = spec.free_parameters();
  // history.csv
  {
    std::ostringstream cs;
    cs << "evaluation,stage,objective";
    for (const auto* p : free) cs << "," << p->name << "_" << (std::string(p->factor.units) == "-" ? "1" : p->factor.units);
    for (const auto& t : spec.targets) cs << "," << target_name(t.kind) << "_" << (std::string(target_units(t.kind)) == "-" ? "1" : target_units(t.kind));
    cs << ",mass_scale_1\n";
    for (const auto& e : ev.history()) {
      cs << e.seq << "," << e.stage << "," << num(e.objective);
      for (double v : e.natural) cs << "," << num(v);
      for (const auto& r : e.targets.rows) cs << "," << num(r.achieved);
      cs << "," << num(e.mass_scale) << "\n";
    }
    io::write_file_atomic(o.out / "history.csv", cs.str());
  }
  io::write_file_atomic(o.out / "material.toml", material_toml(spec, mp, dataset_sha));

  // best_bed/: the best set's bed test again with its full record, in the `bpmcal bed` output
  // layout (the report draws it against the lab record); its comparison must equal the stored one.
  int mismatched = 0;
  BedComparison best_bed = best.bed;
  bool wrote_bed = false;
  if (spec.bed.enabled && o.write_best) {
    const BedTargetResult b = run_calibration_bed(spec.bed, mp, threads);
    best_bed = compare_bed(spec.bed.measured, b);
    auto same = [](double a, double c) { return a == c || (std::isnan(a) && std::isnan(c)); };
    if (!same(best_bed.force_distance, best.bed.force_distance) || !same(best_bed.product_distance, best.bed.product_distance) ||
        !same(best_bed.t10_percent, best.bed.t10_percent))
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
    wrote_bed = true;
  }

  // calibration.json
  JsonWriter w;
  w.begin_object();
  w.member("format", "bpmcal calibration 1");
  w.member("name", spec.name);
  w.member("description", spec.description);
  w.key("provenance").begin_object();
  w.member("dataset", spec.dataset.string());
  w.member("dataset_name", ds.info.name);
  w.member("dataset_sha256", dataset_sha);
  w.member("spec_file", spec.file);
  w.member("spec_sha256", io::sha256_hex(spec.text));
  w.member("spec", spec.text);
  w.member("bpmcal_version", BPMCAL_VERSION);
  w.member("seed", std::to_string(spec.seed));
  w.member("tests_per_evaluation", spec.tests);
  w.member("validation_seed", validation.ran ? std::to_string(validation.seed) : std::string());
  w.member("validation_tests_per_candidate", validation.tests);
  w.member("validation_evaluations", ev.validation_evaluations());
  std::string tnames;
  for (const auto& t : spec.templates) tnames += (tnames.empty() ? "" : ", ") + t.name;
  w.member("templates", tnames);
  w.member("evaluations", static_cast<int>(ev.history().size()));
  w.member("virtual_tests_simulated", ev.simulated_tests());
  w.member("bed_tests_simulated", ev.simulated_beds());
  w.member("tests_in_store_at_start", tests_at_open);
  w.member("ranks", mpi.size());
  w.member("run_time_s", wall);
  {
    const std::time_t now = std::time(nullptr);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%d", std::gmtime(&now));
    w.member("date", std::string(buf));
  }
  w.end_object();
  w.key("parameters").begin_array();
  for (std::size_t j = 0; j < free.size(); ++j) {
    w.begin_object();
    w.member("name", free[j]->name);
    w.member("units", free[j]->factor.units);
    w.member("value", best.natural[j]);
    w.member("coded", best.coded[j]);
    w.member("low", free[j]->factor.low);
    w.member("high", free[j]->factor.high);
    w.member("scale", doe::scale_name(free[j]->factor.scale));
    w.member("active", static_cast<bool>(screening.active[j]));
    w.member("screening", screening.reason[j]);
    double se = kNaN;
    bool ident = false;
    for (std::size_t a = 0; a < refinement.active.size(); ++a)
      if (refinement.active[a] == static_cast<int>(j) && a < refinement.se_natural.size()) {
        se = refinement.se_natural[a];
        ident = refinement.identifiable[a];
      }
    w.member("standard_error", se);
    w.member("identifiable", ident);
    // How many times the rocks (lab and virtual alike: every standard error of the targets
    // scales as 1 / sqrt(n)) would put the 95 % interval within +-10 %, the fixed ones known.
    w.member("rocks_factor_for_10_percent", rocks_factor_for_10_percent(se, best.natural[j]));
    const char* end = screening.active[j] ? range_end(best.coded[j]) : nullptr;
    w.member("at_range_end", end ? end : "");
    if (screening.active[j] && j < screening.dependence.size()) {
      // The value holds with the fixed parameters at their centres: where it would be with each
      // one at an end of its range (ScreeningResult::dependence), and the spread that makes.
      w.member("fixed_range_error", fixed_range_error(screening, free, j, best.natural[j]));
      w.key("depends_on").begin_array();
      for (std::size_t f = 0; f < free.size(); ++f) {
        if (screening.active[f]) continue;
        const double d = screening.dependence[j][f];
        w.begin_object();
        w.member("parameter", free[f]->name);
        w.member("coded_per_coded", d);
        w.member("at_low", doe::to_natural(free[j]->factor, best.coded[j] - d));
        w.member("at_high", doe::to_natural(free[j]->factor, best.coded[j] + d));
        w.end_object();
      }
      w.end_array();
    }
    w.end_object();
  }
  w.end_array();
  w.key("fixed").begin_array();
  for (const auto& p : spec.parameters)
    if (p.fixed) {
      w.begin_object();
      w.member("name", p.name);
      w.member("value", p.value);
      w.end_object();
    }
  w.end_array();
  w.member("mass_scale", mp.mass_scale);
  w.key("correlation").begin_object();
  w.key("parameters").begin_array();
  for (int a : refinement.active) w.value(free[static_cast<std::size_t>(a)]->name);
  w.end_array();
  w.key("matrix").begin_array();
  for (const auto& row : refinement.correlation) {
    w.begin_array();
    for (double c : row) w.value(c);
    w.end_array();
  }
  w.end_array();
  w.member("note", refinement.note);
  // Strongly correlated pairs: the combination a x b^exponent the data fix (parameter_ridge.hpp).
  w.key("ridges").begin_array();
  for (const auto& g : refinement.ridges) {
    w.begin_object();
    w.member("a", free[static_cast<std::size_t>(refinement.active[static_cast<std::size_t>(g.a)])]->name);
    w.member("b", free[static_cast<std::size_t>(refinement.active[static_cast<std::size_t>(g.b)])]->name);
    w.member("correlation", g.correlation);
    w.member("exponent", g.exponent);
    w.member("value", g.value);
    w.member("relative_standard_error", g.relative_se);
    w.member("relative_standard_error_a", g.relative_se_a);
    w.member("relative_standard_error_b", g.relative_se_b);
    w.end_object();
  }
  w.end_array();
  w.end_object();
  w.key("targets").begin_array();
  for (const auto& r : best.targets.rows) {
    w.begin_object();
    w.member("name", target_name(r.kind));
    w.member("units", target_units(r.kind));
    w.member("weight", r.weight);
    w.member("measured", r.measured);
    w.member("achieved", r.achieved);
    w.member("residual", r.residual);
    w.member("standard_error", r.se);
    w.end_object();
  }
  w.end_array();
  w.member("objective", best.objective);
  w.member("best_evaluation", best.seq);
  w.member("tests_behind_targets", static_cast<int>(best.outcomes.size()));
  if (spec.bed.enabled) {
    // The bed targets' measured and simulated curves at the best set (the report's figures).
    const BedMeasured& bm = spec.bed.measured;
    auto array = [&](const char* name, const std::vector<double>& v, double scale) {
      w.key(name).begin_array();
      for (double x : v) w.value(x * scale);
      w.end_array();
    };
    w.key("bed").begin_object();
    w.member("spec", spec.bed.spec_file.string());
    w.member("dataset", spec.bed.dataset.string());
    w.member("dataset_sha256", spec.bed.dataset_sha256);
    w.member("record", bm.record);
    w.member("best_dir", wrote_bed ? std::string("best_bed") : std::string());
    w.member("energy_J_kg", bm.energy_J_kg);
    w.member("measured_t10_percent", bm.t10_percent);
    w.member("simulated_t10_percent", best_bed.t10_percent);
    w.member("energy_reached", best_bed.energy_reached);
    w.member("simulated_energy_J_kg", best_bed.specific_energy_J_kg);
    w.member("t10_reference_mm", 1e3 * bm.t10_reference_m);
    w.member("force_distance", best_bed.force_distance);
    w.member("product_distance", best_bed.product_distance);
    w.member("broken_bonds", best_bed.broken_bonds);
    w.member("bonds", best_bed.bonds);
    array("strains", bm.strains, 1.0);
    array("measured_force_N", bm.force_N, 1.0);
    array("simulated_force_N", best_bed.force_N, 1.0);
    array("sieves_mm", bm.sieve_m, 1e3);
    array("measured_passing_percent", bm.passing_percent, 1.0);
    array("simulated_passing_percent", best_bed.passing_percent, 1.0);
    w.end_object();
  }
  w.key("screening").begin_object();
  w.member("ran", screening.ran);
  w.member("design", screening.design_label);
  w.key("responses").begin_array();
  for (const auto& r : screening.responses) {
    w.begin_object();
    w.member("response", r.name);
    w.member("lenth_margin", r.margin);
    w.member("substituted_runs", r.substituted);
    if (r.substituted > 0) w.member("substituted_by", r.substituted_from_model ? "main-effects model" : "mean of the observed runs");
    w.key("main_effects").begin_object();
    for (std::size_t j = 0; j < free.size(); ++j) w.member(free[j]->name, r.main_effect[j]);
    w.end_object();
    w.end_object();
  }
  w.end_array();
  // The decision: each parameter's effect on the weighted residuals, and the part of it the
  // parameters chosen before it (or, if fixed, all chosen) do not explain.
  w.member("min_effect", spec.screening.min_effect);
  w.key("weighted_effects").begin_object();
  for (std::size_t j = 0; j < screening.total_effect.size() && j < free.size(); ++j) {
    w.key(free[j]->name).begin_object();
    w.member("total", screening.total_effect[j]);
    w.member("unexplained", screening.unique_effect[j]);
    w.member("active", static_cast<bool>(screening.active[j]));
    if (j < screening.bootstrap_fraction.size()) w.member("bootstrap_fraction", screening.bootstrap_fraction[j]);
    w.end_object();
  }
  w.end_object();
  w.member("bootstrap_resamples", screening.bootstrap_resamples);
  w.key("bootstrap_sets").begin_array();
  for (const auto& [set, n] : screening.bootstrap_sets) {
    w.begin_object();
    w.key("active").begin_array();
    for (int j : set) w.value(free[static_cast<std::size_t>(j)]->name);
    w.end_array();
    w.member("fraction", static_cast<double>(n) / std::max(1, screening.bootstrap_resamples));
    w.end_object();
  }
  w.end_array();
  w.end_object();
  w.key("fitting").begin_object();
  w.member("direct_search", fitting.direct);
  w.member("note", fitting.note);
  w.key("active").begin_array();
  for (int a : fitting.active) w.value(free[static_cast<std::size_t>(a)]->name);
  w.end_array();
  w.key("rounds").begin_array();
  for (const auto& r : fitting.rounds) {
    w.begin_object();
    w.member("iteration", r.iteration);
    w.member("method", r.method);
    w.member("radius", r.radius);
    w.member("predicted", r.predicted);
    w.member("achieved", r.achieved);
    w.member("evaluation", r.seq);
    w.member("improved", r.improved);
    w.end_object();
  }
  w.end_array();
  w.key("surrogates").begin_array();
  for (const auto& m : fitting.models) {
    w.begin_object();
    w.member("target", m.target);
    w.member("r2", m.r2);
    w.member("r2_pred", m.r2_pred);
    w.member("points", m.points);
    w.member("order", m.order);
    w.key("terms").begin_array();
    for (std::size_t c = 0; c < m.terms.size(); ++c) {
      w.begin_object();
      w.member("term", m.terms[c]);
      w.member("coef", m.coef[c]);
      w.end_object();
    }
    w.end_array();
    w.end_object();
  }
  w.end_array();
  w.end_object();
  w.key("validation").begin_object();
  w.member("ran", validation.ran);
  w.member("tests_per_candidate", validation.tests);
  w.key("candidates").begin_array();
  for (const auto& c : validation.candidates) {
    w.begin_object();
    w.member("evaluation", c.seq);
    w.member("stage", c.stage);
    w.member("plan_objective", c.plan_objective);
    w.member("validation_objective", c.validation_objective);
    w.member("pooled_objective", c.pooled_objective);
    w.member("chosen", c.chosen);
    w.member("model", c.model);
    w.end_object();
  }
  w.end_array();
  // The surface's minimum (surface_minimum.hpp): the result when used.
  w.key("surface").begin_object();
  w.member("computed", surface.ok);
  w.member("used", surface_used);
  w.member("reason", surface.reason);
  w.member("points", surface.points);
  w.member("tie_break", spec.validation.surface_tie_break);
  w.member("scatter_log", surface.scatter);
  w.member("scatter_objective", surface.scatter_objective);
  w.member("predicted_objective", surface.predicted_objective);
  w.member("candidate_predicted_objective", surface.start_predicted_objective);
  w.member("pooled_objective", surface_pooled);
  w.member("candidate_evaluation", validation.chosen.seq);
  w.member("candidate_pooled_objective", validation.ran ? validation.chosen.objective : kNaN);
  w.end_object();
  // The models fitted ([screening] models): each one's active set, how often the bootstrap
  // chose it, and its best candidate on the pooled rocks.
  w.key("models").begin_array();
  for (std::size_t m = 0; m < models.size(); ++m) {
    w.begin_object();
    w.key("active").begin_array();
    for (std::size_t j = 0; j < models[m].size(); ++j)
      if (models[m][j]) w.value(free[j]->name);
    w.end_array();
    w.member("bootstrap_fraction", m < screened.model_fraction.size() ? screened.model_fraction[m] : kNaN);
    w.member("best_pooled_objective", model_best_pooled(validation, static_cast<int>(m)));
    w.member("chosen", m == chosen_model);
    w.end_object();
  }
  w.end_array();
  w.end_object();
  w.key("refinement").begin_object();
  w.member("ran", refinement.ran);
  w.member("summary", refinement.summary);
  w.member("start_objective", refinement.start_objective);
  w.member("end_objective", refinement.end_objective);
  w.member("covariance", refinement.covariance_ok);
  w.key("jacobian").begin_object();
  w.member("method", refinement.jacobian);
  w.member("points", refinement.jacobian_points);
  w.member("radius_coded", refinement.jacobian_radius);
  w.member("scatter_standard_errors", refinement.jitter);
  w.key("central_difference_standard_errors").begin_object();
  for (std::size_t a = 0; a < refinement.active.size() && a < refinement.se_natural_central.size(); ++a)
    w.member(free[static_cast<std::size_t>(refinement.active[a])]->name, refinement.se_natural_central[a]);
  w.end_object();
  w.member("region_points", refinement.region_points);
  w.key("near_standard_errors").begin_object();
  for (std::size_t a = 0; a < refinement.active.size() && a < refinement.se_natural_near.size(); ++a)
    w.member(free[static_cast<std::size_t>(refinement.active[a])]->name, refinement.se_natural_near[a]);
  w.end_object();
  w.key("region_standard_errors").begin_object();
  for (std::size_t a = 0; a < refinement.active.size() && a < refinement.se_natural_region.size(); ++a)
    w.member(free[static_cast<std::size_t>(refinement.active[a])]->name, refinement.se_natural_region[a]);
  w.end_object();
  w.end_object();
  w.end_object();
  w.key("history").begin_array();
  for (const auto& e : ev.history()) {
    w.begin_object();
    w.member("evaluation", e.seq);
    w.member("stage", e.stage);
    w.member("objective", e.objective);
    w.end_object();
  }
  w.end_array();
  w.end_object();
  io::write_file_atomic(o.out / "calibration.json", w.str());

  // The library record: the calibrated material, self-contained (templates embedded).
  {
    SpbConfig cfg = spec.base_config;
    cfg.material = mp.material;
    cfg.options = mp.options;
    cfg.plan = ev.batch_plan();
    CalibratedMaterial cm = material_from_config(spec.name, cfg);
    cm.description = spec.description;
    cm.rock_description = ds.info.rock;
    cm.status = "calibrated";
    cm.provenance.dataset_name = ds.info.name;
    cm.provenance.dataset_path = spec.dataset.string();
    cm.provenance.dataset_sha256 = dataset_sha;
    cm.provenance.calibration_spec = spec.text;
    cm.provenance.design_summary = screening.design_label;
    for (const auto& e : ev.history()) cm.provenance.objective_history.push_back({e.seq, e.stage, e.objective});
    cm.provenance.bpmcal_version = BPMCAL_VERSION;
    {
      const std::time_t now = std::time(nullptr);
      char buf[32];
      std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
      cm.provenance.date = buf;
    }
    cm.provenance.seeds = {{"plan", spec.seed}};
    if (validation.ran) cm.provenance.seeds.push_back({"validation", validation.seed});
    const std::size_t kf = free.size();
    std::vector<double> se(kf, kNaN);
    std::vector<int> slot(kf, -1);
    for (std::size_t a = 0; a < refinement.active.size(); ++a) {
      const auto j = static_cast<std::size_t>(refinement.active[a]);
      slot[j] = static_cast<int>(a);
      if (a < refinement.se_natural.size()) se[j] = refinement.se_natural[a];
    }
    for (std::size_t j = 0; j < kf; ++j)
      cm.parameters.push_back({free[j]->name, free[j]->factor.units, best.natural[j], se[j]});
    if (refinement.covariance_ok) {
      // Parameters fixed by screening carry no uncertainty: zero correlation with the others.
      cm.correlation.assign(kf, std::vector<double>(kf, 0.0));
      for (std::size_t i = 0; i < kf; ++i) {
        cm.correlation[i][i] = 1.0;
        for (std::size_t j = 0; j < kf; ++j)
          if (slot[i] >= 0 && slot[j] >= 0)
            cm.correlation[i][j] = refinement.correlation[static_cast<std::size_t>(slot[i])][static_cast<std::size_t>(slot[j])];
      }
    }
    for (const auto& r : best.targets.rows)
      cm.targets.push_back({target_name(r.kind), target_units(r.kind), r.measured, r.achieved});
    double hmin = 0.0, hmax = 0.0;
    if (!spec.heights_m.empty()) {
      hmin = *std::min_element(spec.heights_m.begin(), spec.heights_m.end());
      hmax = *std::max_element(spec.heights_m.begin(), spec.heights_m.end());
    }
    cm.validity.height_min_m = hmin;
    cm.validity.height_max_m = hmax;
    // The quasi-static check halves the speed: the record holds for that range.
    cm.validity.plate_speed_min_m_s = 0.5 * mp.options.press.speed;
    cm.validity.plate_speed_max_m_s = mp.options.press.speed;
    io::write_file_atomic(o.out / (spec.name + ".toml"), material_record_text(cm));
    if (!o.library.empty()) add_material(Library(Library::resolve_root(o.library)), cm, true);
  }

  // best/: the best set's virtual tests with full records, through the batch runner (the same
  // tests, so the same outcomes: checked).
  if (o.write_best) {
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

  // --- The table. ---
  out << "\nCalibrated " << spec.name << " in " << duration_text(wall) << " (" << ev.history().size()
      << " evaluations, " << ev.simulated_tests() << " virtual tests"
      << (spec.bed.enabled ? " and " + std::to_string(ev.simulated_beds()) + " bed tests" : std::string()) << " simulated"
      << (ev.simulated_tests() < static_cast<int>(ev.history().size()) * spec.tests ? ", the rest from the store" : "")
      << "); best: evaluation " << best.seq << " (" << best.stage << "), objective " << fmt4(best.objective);
  if (surface_used)
    out << " on " << best.outcomes.size() << " rocks (the plan's and " << validation.tests
        << " others, validation seed " << validation.seed << "), achieved targets of both:\n  the minimum of the targets' planes"
        << " through " << surface.points << " evaluations of the model (predicted objective " << fmt4(surface.predicted_objective)
        << ", scatter " << fmt4(surface.scatter) << " in log(achieved / measured)), not the best single evaluation: evaluation "
        << validation.chosen.seq << ", the best of " << validation.candidates.size() << " candidates on the pooled rocks, "
        << fmt4(validation.chosen.objective);
  else if (validation.ran)
    out << " on " << best.outcomes.size() << " rocks: the best of " << validation.candidates.size()
        << " candidates re-run on " << validation.tests << " other rocks (validation seed " << validation.seed
        << "), achieved targets of both" << (spec.validation.surface ? ";\n  not the minimum of the targets' planes: " + surface.reason : std::string());
  out << "\n";
  if (models.size() > 1) {
    // Model selection on the pooled rocks: the active sets fitted and the best of each.
    out << "  models fitted (active sets of the screening's bootstrap; the result is the best on the pooled rocks):\n";
    for (std::size_t m = 0; m < models.size(); ++m) {
      std::string names;
      for (std::size_t j = 0; j < models[m].size(); ++j)
        if (models[m][j]) names += (names.empty() ? "" : ", ") + free[j]->name;
      char line[320];
      std::snprintf(line, sizeof line, "    {%s}: %s of resamples, best pooled objective %s%s\n", names.c_str(),
                    (fmt4(100.0 * screened.model_fraction[m]) + " %").c_str(), fmt4(model_best_pooled(validation, static_cast<int>(m))).c_str(),
                    m == chosen_model ? "  <- chosen" : m == 0 ? "  (the screening's choice)" : "");
      out << line;
    }
  }
  out << "\n";
  out << "  target               measured     achieved   error\n";
  for (const auto& r : best.targets.rows) {
    const Shown s = shown(r.kind);
    char line[160];
    if (target_is_distance(r.kind))
      std::snprintf(line, sizeof line, "  %-19s %9s %12.4f %7s  (%s)\n", target_name(r.kind), "0", r.achieved, "",
                    r.kind == TargetKind::strength_distance ? "W1 / measured mean"
                    : r.kind == TargetKind::compression_distance ? "W1 / measured median"
                    : r.kind == TargetKind::bed_force_curve ? "RMS relative force at fixed strains"
                                                            : "RMS passing fraction at the lab sieves");
    else
      std::snprintf(line, sizeof line, "  %-19s %9.3f %12.3f %+6.1f %%  %s\n", target_name(r.kind), r.measured * s.factor,
                    r.achieved * s.factor, 100.0 * r.residual, s.unit);
    out << line;
  }
  // "fixed ranges": the spread the fixed parameters' ranges put on an active value (fixed_range_error).
  out << "\n  parameter           value           std error  fixed ranges  screening\n";
  for (std::size_t j = 0; j < free.size(); ++j) {
    double se = kNaN;
    for (std::size_t a = 0; a < refinement.active.size(); ++a)
      if (refinement.active[a] == static_cast<int>(j) && a < refinement.se_natural.size()) se = refinement.se_natural[a];
    char line[240], value[64], error[32], ranges[32];
    std::snprintf(value, sizeof value, "%.4g %s", best.natural[j], free[j]->factor.units.c_str());
    std::snprintf(error, sizeof error, std::isfinite(se) ? "%.2g" : "-", se);
    const double fr = screening.ran ? fixed_range_error(screening, free, j, best.natural[j]) : kNaN;
    std::snprintf(ranges, sizeof ranges, std::isfinite(fr) ? "%.2g" : "-", fr);
    const char* end = screening.active[j] ? range_end(best.coded[j]) : nullptr;
    std::snprintf(line, sizeof line, "  %-19s %-15s %-10s %-13s %s%s%s%s\n", free[j]->name.c_str(), value, error, ranges,
                  screening.active[j] ? "active" : "fixed by screening", end ? ", at the " : "", end ? end : "",
                  end ? " end of its range" : "");
    out << line;
  }
  for (const auto& g : refinement.ridges) {
    const std::string& a = free[static_cast<std::size_t>(refinement.active[static_cast<std::size_t>(g.a)])]->name;
    const std::string& b = free[static_cast<std::size_t>(refinement.active[static_cast<std::size_t>(g.b)])]->name;
    char line[320];
    std::snprintf(line, sizeof line,
                  "  ridge: %s and %s (correlation %+.2f): the data fix %s x %s^%.3g = %.4g within %.1f %%, each alone "
                  "only within %.0f %% and %.0f %% (one standard error)\n",
                  a.c_str(), b.c_str(), g.correlation, a.c_str(), b.c_str(), g.exponent, g.value, 100.0 * g.relative_se,
                  100.0 * g.relative_se_a, 100.0 * g.relative_se_b);
    out << line;
  }
  // Where the standard errors come from (regression_jacobian.hpp), and what central differences
  // alone would have said.
  if (refinement.covariance_ok) {
    if (refinement.jacobian == "regression") {
      std::string cd;
      for (std::size_t a = 0; a < refinement.active.size() && a < refinement.se_natural_central.size(); ++a) {
        char b[96];
        std::snprintf(b, sizeof b, "%s%s %.2g", cd.empty() ? "" : ", ",
                      free[static_cast<std::size_t>(refinement.active[a])]->name.c_str(), refinement.se_natural_central[a]);
        cd += b;
      }
      char line[200];
      std::snprintf(line, sizeof line,
                    "  standard errors: slopes of a plane through %d evaluations within %.2g coded units of the result "
                    "(scatter about it %.2g target standard errors)",
                    refinement.jacobian_points, refinement.jacobian_radius, refinement.jitter);
      out << line << "; central differences alone: " << (cd.empty() ? "-" : cd) << "\n";
      if (!refinement.se_natural_region.empty()) {
        std::string near, region;
        for (std::size_t a = 0; a < refinement.active.size() && a < refinement.se_natural_region.size(); ++a) {
          char b[96], g[96];
          const char* name = free[static_cast<std::size_t>(refinement.active[a])]->name.c_str();
          std::snprintf(b, sizeof b, "%s%s %.2g", near.empty() ? "" : ", ", name, refinement.se_natural_near[a]);
          std::snprintf(g, sizeof g, "%s%s %.2g", region.empty() ? "" : ", ", name, refinement.se_natural_region[a]);
          near += b;
          region += g;
        }
        out << "    the larger of that plane's (" << near << ") and the plane's through all " << refinement.region_points
            << " evaluations of the model after screening (" << region << ") is given: where a ridge bends, the near plane"
            << " sees only its local direction\n";
      }
    } else if (spec.refinement.jacobian_radius > 0.0) {
      out << "  standard errors: central differences (" << refinement.jacobian_points << " evaluations within "
          << fmt4(spec.refinement.jacobian_radius) << " coded units of the result: too few for a plane)\n";
    }
  }
  // How much more data each active parameter needs to be known within 10 % (95 %).
  {
    std::string more;
    for (std::size_t a = 0; a < refinement.active.size() && a < refinement.se_natural.size(); ++a) {
      const auto j = static_cast<std::size_t>(refinement.active[a]);
      const double k = rocks_factor_for_10_percent(refinement.se_natural[a], best.natural[j]);
      if (!std::isfinite(k)) continue;
      char b[96];
      std::snprintf(b, sizeof b, "%s%s %s", more.empty() ? "" : ", ", free[j]->name.c_str(),
                    k <= 1.0 ? "now" : ("x" + fmt4(std::ceil(k * 10.0) / 10.0)).c_str());
      more += b;
    }
    if (!more.empty())
      out << "  rocks to know each within 10 % (95 %, the fixed ones known; lab and per set alike): " << more << "\n";
  }
  // What the fixed parameters' centres hold up: where the active values would be with a fixed one
  // at either end of its range, where that moves them by 5 % or more.
  {
    std::ostringstream dep;
    for (std::size_t f = 0; f < free.size() && screening.ran; ++f) {
      if (screening.active[f]) continue;
      std::string moved;
      for (std::size_t a = 0; a < free.size() && a < screening.dependence.size(); ++a) {
        if (!screening.active[a]) continue;
        const double d = screening.dependence[a][f];
        const double lo = doe::to_natural(free[a]->factor, best.coded[a] - d);
        const double hi = doe::to_natural(free[a]->factor, best.coded[a] + d);
        const double v = best.natural[a];
        if (!(v != 0.0) || !(std::max(std::abs(lo - v), std::abs(hi - v)) >= 0.05 * std::abs(v))) continue;
        char b[160];
        std::snprintf(b, sizeof b, "%s%s %.3g .. %.3g %s (%+.0f %% .. %+.0f %%)", moved.empty() ? "" : ", ",
                      free[a]->name.c_str(), lo, hi, free[a]->factor.units.c_str(), 100.0 * (lo / v - 1.0),
                      100.0 * (hi / v - 1.0));
        moved += b;
      }
      if (moved.empty()) continue;
      dep << "    " << free[f]->name << " " << fmt4(free[f]->factor.low) << " .. " << fmt4(free[f]->factor.high) << " "
          << free[f]->factor.units << ": " << moved << "\n";
    }
    if (!dep.str().empty())
      out << "  the active values hold with the fixed ones at their centres; with one at the ends of its range\n"
          << "  they would be (the screening's linear model; calibration.json: depends_on, fixed_range_error):\n"
          << dep.str();
  }
  for (std::size_t j = 0; j < free.size(); ++j)
    if (const char* end = screening.active[j] ? range_end(best.coded[j]) : nullptr)
      out << "  note: " << free[j]->name << " ended at the " << end
          << " end of its range: widen the range, or read the value as a bound (its standard error assumes it could move on)\n";
  // A screening decision that a resample of the plan's rocks would often reverse.
  for (std::size_t j = 0; j < free.size() && j < screening.bootstrap_fraction.size(); ++j) {
    const double f = screening.bootstrap_fraction[j];
    if (!(f > 0.2 && f < 0.8)) continue;
    char pct[16];
    std::snprintf(pct, sizeof pct, "%.0f", 100.0 * (screening.active[j] ? 1.0 - f : f));
    out << "  note: the result " << (screening.active[j] ? "frees " : "fixes ") << free[j]->name << ", yet the screening "
        << (screening.active[j] ? "fixes" : "frees") << " it in " << pct << " % of " << screening.bootstrap_resamples
        << " bootstrap resamples of the rocks: a decision of these rocks more than of the data;"
        << (screening.active[j] ? " its value may trade with another's"
                                : " held at its centre, it may bias the active ones")
        << " (fix it from other knowledge, or run more tests per set)\n";
  }
  char ms[64];
  std::snprintf(ms, sizeof ms, "%.4g", mp.mass_scale);
  out << "  mass scale " << ms << " (wave-speed rule; density x this factor)\n";
  if (!refinement.note.empty()) out << "  " << refinement.note << "\n";
  if (spec.bed.enabled && !best.bed.energy_reached)
    out << "  note: the best set's bed test ended at " << num(best.bed.specific_energy_J_kg) << " J/kg, below the lab energy "
        << num(spec.bed.measured.energy_J_kg) << " J/kg: bed_t10 is its final t10 (a lower bound)\n";
  if (mismatched) out << "  WARNING: " << mismatched << " tests of best/ or best_bed/ differ from the stored outcomes\n";
  out << "wrote " << o.out.string() << " (" << spec.name << ".toml library record, calibration.json, material.toml, "
      << "history.csv, best/, " << (wrote_bed ? "best_bed/, " : "") << "campaign.sqlite)";
  if (!o.library.empty()) out << "; added " << spec.name << " to the library " << Library::resolve_root(o.library).string();
  out << "\n";
  return 0;
}

}  // namespace bpmcal::calib
