#include "calibration/calibrate/calibration_result.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "doe/factor.hpp"

#include "calibration/util/atomic_file.hpp"
#include "calibration/util/input_error.hpp"
#include "calibration/util/json.hpp"
#include "calibration/util/number_text.hpp"

namespace bpmcal::calib {

namespace {

using Json = nlohmann::ordered_json;

// Numbers as the project's files print them (util/json.hpp: 15 significant digits, non-finite
// as null).
Json num(double v) { return json_number_or_null(v); }

Json numbers(const std::vector<double>& v, double scale = 1.0) {
  Json a = Json::array();
  for (double x : v) a.push_back(num(x * scale));
  return a;
}

Json names(const std::vector<std::string>& v) {
  Json a = Json::array();
  for (const auto& s : v) a.push_back(s);
  return a;
}

Json named_values(const std::vector<NamedValue>& v) {
  Json o = Json::object();
  for (const auto& nv : v) o[nv.name] = num(nv.value);
  return o;
}

Json provenance_json(const CalibrationProvenance& p) {
  return Json{{"dataset", p.dataset},
              {"dataset_name", p.dataset_name},
              {"dataset_sha256", p.dataset_sha256},
              {"spec_file", p.spec_file},
              {"spec_sha256", p.spec_sha256},
              {"spec", p.spec_text},
              {"bpmcal_version", p.bpmcal_version},
              {"seed", p.seed},
              {"tests_per_evaluation", p.tests_per_evaluation},
              {"validation_seed", p.validation_seed},
              {"validation_tests_per_candidate", p.validation_tests_per_candidate},
              {"validation_evaluations", p.validation_evaluations},
              {"templates", p.templates},
              {"evaluations", p.evaluations},
              {"virtual_tests_simulated", p.virtual_tests_simulated},
              {"bed_tests_simulated", p.bed_tests_simulated},
              {"tests_in_store_at_start", p.tests_in_store_at_start},
              {"ranks", p.ranks},
              {"run_time_s", p.run_time_s ? num(*p.run_time_s) : Json(nullptr)},
              {"date", p.date}};
}

Json parameter_json(const ParameterResult& p) {
  Json o{{"name", p.name},           {"units", p.units},
         {"value", num(p.value)},    {"coded", num(p.coded)},
         {"low", num(p.low)},        {"high", num(p.high)},
         {"scale", p.scale},         {"active", p.active},
         {"screening", p.screening}, {"standard_error", num(p.standard_error)},
         {"identifiable", p.identifiable}, {"rocks_factor_for_10_percent", num(p.rocks_factor)},
         {"at_range_end", p.at_range_end}};
  if (p.dependence_known) {
    o["fixed_range_error"] = num(p.fixed_range_error);
    Json deps = Json::array();
    for (const auto& d : p.depends_on)
      deps.push_back({{"parameter", d.parameter},
                      {"coded_per_coded", num(d.coded_per_coded)},
                      {"at_low", num(d.at_low)},
                      {"at_high", num(d.at_high)}});
    o["depends_on"] = deps;
  }
  return o;
}

Json correlation_json(const CalibrationResult& r) {
  Json matrix = Json::array();
  for (const auto& row : r.correlation) matrix.push_back(numbers(row));
  Json ridges = Json::array();
  for (const auto& g : r.ridges)
    ridges.push_back({{"a", g.a},
                      {"b", g.b},
                      {"correlation", num(g.correlation)},
                      {"exponent", num(g.exponent)},
                      {"value", num(g.value)},
                      {"relative_standard_error", num(g.relative_se)},
                      {"relative_standard_error_a", num(g.relative_se_a)},
                      {"relative_standard_error_b", num(g.relative_se_b)}});
  return Json{{"parameters", names(r.correlation_parameters)},
              {"matrix", matrix},
              {"note", r.correlation_note},
              {"ridges", ridges}};
}

Json bed_json(const BedResultSection& b) {
  return Json{{"spec", b.spec},
              {"dataset", b.dataset},
              {"dataset_sha256", b.dataset_sha256},
              {"record", b.record},
              {"best_dir", b.best_dir},
              {"energy_J_kg", num(b.energy_J_kg)},
              {"measured_t10_percent", num(b.measured_t10_percent)},
              {"simulated_t10_percent", num(b.simulated_t10_percent)},
              {"energy_reached", b.energy_reached},
              {"simulated_energy_J_kg", num(b.simulated_energy_J_kg)},
              {"t10_reference_mm", num(b.t10_reference_mm)},
              {"force_distance", num(b.force_distance)},
              {"product_distance", num(b.product_distance)},
              {"broken_bonds", b.broken_bonds},
              {"bonds", b.bonds},
              {"strains", numbers(b.strains)},
              {"measured_force_N", numbers(b.measured_force_N)},
              {"simulated_force_N", numbers(b.simulated_force_N)},
              {"sieves_mm", numbers(b.sieves_mm)},
              {"measured_passing_percent", numbers(b.measured_passing_percent)},
              {"simulated_passing_percent", numbers(b.simulated_passing_percent)}};
}

Json screening_json(const ScreeningSummary& s) {
  Json responses = Json::array();
  for (const auto& r : s.responses) {
    Json o{{"response", r.response}, {"lenth_margin", num(r.lenth_margin)}, {"substituted_runs", r.substituted_runs}};
    if (r.substituted_runs > 0) o["substituted_by"] = r.substituted_by;
    Json me = Json::object();
    for (const auto& [k, v] : r.main_effects) me[k] = num(v);
    o["main_effects"] = me;
    responses.push_back(o);
  }
  Json effects = Json::object();
  for (const auto& e : s.weighted_effects) {
    Json o{{"total", num(e.total)}, {"unexplained", num(e.unexplained)}, {"active", e.active}};
    if (!std::isnan(e.bootstrap_fraction)) o["bootstrap_fraction"] = num(e.bootstrap_fraction);
    effects[e.parameter] = o;
  }
  Json sets = Json::array();
  for (const auto& [set, fraction] : s.bootstrap_sets) sets.push_back({{"active", names(set)}, {"fraction", num(fraction)}});
  return Json{{"ran", s.ran},
              {"design", s.design},
              {"responses", responses},
              {"min_effect", num(s.min_effect)},
              {"weighted_effects", effects},
              {"bootstrap_resamples", s.bootstrap_resamples},
              {"bootstrap_sets", sets}};
}

Json fitting_json(const FittingSummary& f) {
  Json rounds = Json::array();
  for (const auto& r : f.rounds)
    rounds.push_back({{"iteration", r.iteration},
                      {"method", r.method},
                      {"radius", num(r.radius)},
                      {"predicted", num(r.predicted)},
                      {"achieved", num(r.achieved)},
                      {"evaluation", r.evaluation},
                      {"improved", r.improved}});
  Json models = Json::array();
  for (const auto& m : f.surrogates) {
    Json terms = Json::array();
    for (const auto& t : m.terms) terms.push_back({{"term", t.label}, {"powers", t.powers}, {"coef", num(t.coef)}});
    models.push_back({{"target", m.target},
                      {"r2", num(m.r2)},
                      {"r2_pred", num(m.r2_pred)},
                      {"points", m.points},
                      {"order", m.order},
                      {"terms", terms}});
  }
  return Json{{"direct_search", f.direct_search},
              {"min_r2", num(f.min_r2)},
              {"note", f.note},
              {"active", names(f.active)},
              {"rounds", rounds},
              {"surrogates", models}};
}

Json prediction_json(const PredictionCheck& p) {
  Json rows = Json::array();
  for (const auto& c : p.comparisons)
    rows.push_back({{"quantity", c.quantity},
                    {"units", c.units},
                    {"tolerance", num(c.tolerance)},
                    {"lab", num(c.lab)},
                    {"lab_standard_error", num(c.lab_se)},
                    {"lab_rocks", c.lab_n},
                    {"virtual", num(c.virtual_value)},
                    {"virtual_standard_error", num(c.virtual_se)},
                    {"virtual_rocks", c.virtual_n},
                    {"difference", num(c.difference)},
                    {"difference_standard_error", num(c.difference_se)},
                    {"within_tolerance", c.within},
                    {"verdict", c.verdict},
                    {"virtual_rocks_to_decide", c.virtual_rocks_to_decide},
                    {"lab_limited", c.lab_limited}});
  return Json{{"ran", p.ran},     {"message", p.message}, {"seed", p.seed},       {"tests", p.tests},
              {"valid", p.valid}, {"broken", p.broken},   {"verdict", p.verdict}, {"comparisons", rows}};
}

Json validation_json(const ValidationSummary& v) {
  Json candidates = Json::array();
  for (const auto& c : v.candidates)
    candidates.push_back({{"evaluation", c.evaluation},
                          {"stage", c.stage},
                          {"plan_objective", num(c.plan_objective)},
                          {"validation_objective", num(c.validation_objective)},
                          {"pooled_objective", num(c.pooled_objective)},
                          {"chosen", c.chosen},
                          {"model", c.model}});
  const SurfaceSummary& s = v.surface;
  Json surface{{"enabled", s.enabled},
               {"computed", s.computed},
               {"used", s.used},
               {"reason", s.reason},
               {"points", s.points},
               {"tie_break", num(s.tie_break)},
               {"scatter_log", num(s.scatter_log)},
               {"scatter_objective", num(s.scatter_objective)},
               {"predicted_objective", num(s.predicted_objective)},
               {"candidate_predicted_objective", num(s.candidate_predicted_objective)},
               {"pooled_objective", num(s.pooled_objective)},
               {"candidate_evaluation", s.candidate_evaluation},
               {"candidate_pooled_objective", num(s.candidate_pooled_objective)}};
  Json models = Json::array();
  for (const auto& m : v.models)
    models.push_back({{"active", names(m.active)},
                      {"bootstrap_fraction", num(m.bootstrap_fraction)},
                      {"best_pooled_objective", num(m.best_pooled_objective)},
                      {"chosen", m.chosen}});
  return Json{{"ran", v.ran},
              {"tests_per_candidate", v.tests_per_candidate},
              {"candidates", candidates},
              {"surface", surface},
              {"models", models}};
}

Json refinement_json(const RefinementSummary& r) {
  Json jacobian{{"method", r.jacobian_method},
                {"points", r.jacobian_points},
                {"radius_coded", num(r.jacobian_radius)},
                {"radius_requested", num(r.jacobian_radius_requested)},
                {"scatter_standard_errors", num(r.jacobian_scatter)},
                {"central_difference_standard_errors", named_values(r.central_standard_errors)},
                {"region_points", r.region_points},
                {"near_standard_errors", named_values(r.near_standard_errors)},
                {"region_standard_errors", named_values(r.region_standard_errors)}};
  return Json{{"ran", r.ran},
              {"summary", r.summary},
              {"start_objective", num(r.start_objective)},
              {"end_objective", num(r.end_objective)},
              {"covariance", r.covariance},
              {"jacobian", jacobian}};
}

Json matrix_json(const std::vector<std::vector<double>>& m) {
  Json a = Json::array();
  for (const auto& row : m) a.push_back(numbers(row));
  return a;
}

Json posterior_json(const PosteriorSection& p) {
  Json emulators = Json::array();
  for (const auto& e : p.emulators)
    emulators.push_back({{"target", e.target},
                         {"points", e.points},
                         {"predicted_r2", num(e.predicted_r2)},
                         {"interior_points", e.interior_points},
                         {"interior_predicted_r2", num(e.interior_predicted_r2)},
                         {"independent_noise_fraction", num(e.independent_noise_fraction)}});
  Json params = Json::array();
  for (const auto& q : p.parameters)
    params.push_back({{"name", q.name},
                      {"units", q.units},
                      {"median", num(q.median)},
                      {"lower95", num(q.lower95)},
                      {"upper95", num(q.upper95)},
                      {"prior_fraction", num(q.prior_fraction)},
                      {"not_identified", q.not_identified}});
  Json dirs = Json::array();
  for (const auto& d : p.directions)
    dirs.push_back({{"text", d.text},
                    {"exponents", named_values(d.exponents)},
                    {"relative_half_width95", num(d.relative_half_width95)},
                    {"prior_fraction", num(d.prior_fraction)},
                    {"not_identified", d.not_identified}});
  Json combos = Json::array();
  for (const auto& c : p.combinations)
    combos.push_back({{"label", c.label},
                      {"text", c.text},
                      {"exponents", named_values(c.exponents)},
                      {"linear", names(c.linear)},
                      {"median", num(c.median)},
                      {"lower95", num(c.lower95)},
                      {"upper95", num(c.upper95)},
                      {"relative_half_width95", num(c.relative_half_width95)},
                      {"lab_floor_half_width95", num(c.lab_floor_half_width95)}});
  Json anchor = Json::array();
  for (const auto& a : p.anchor)
    anchor.push_back({{"target", a.target},
                      {"used", a.used},
                      {"batch_ln", num(a.batch_ln)},
                      {"fresh_ln", num(a.fresh_ln)},
                      {"fresh_se_ln", num(a.fresh_se_ln)},
                      {"prior_se_ln", num(a.prior_se)},
                      {"offset_ln", num(a.offset)},
                      {"offset_se_ln", num(a.offset_se)}});
  return Json{{"ran", p.ran},
              {"message", p.message},
              {"emulators", emulators},
              {"anchor_tests", p.anchor_tests},
              {"anchor", anchor},
              {"combinations", combos},
              {"r_hat", named_values(p.r_hat)},
              {"effective_sample_size", named_values(p.effective_sample_size)},
              {"min_effective_sample_size", num(p.min_effective_sample_size)},
              {"floor_max_r_hat", num(p.floor_max_r_hat)},
              {"parameters", params},
              {"correlation", matrix_json(p.correlation)},
              {"directions", dirs},
              {"information_targets", names(p.information_targets)},
              {"sensitivity", matrix_json(p.sensitivity)},
              {"variance_reduction", matrix_json(p.variance_reduction)},
              {"samples", p.samples},
              {"added_evaluations", p.added_evaluations},
              {"acceptance_rate", num(p.acceptance_rate)},
              {"max_r_hat", num(p.max_r_hat)}};
}

Json history_json(const std::vector<HistoryEntry>& h) {
  Json a = Json::array();
  for (const auto& e : h) {
    Json o{{"evaluation", e.evaluation}, {"stage", e.stage}, {"objective", num(e.objective)}};
    if (!e.parameters.empty()) o["parameters"] = numbers(e.parameters);
    a.push_back(o);
  }
  return a;
}

Json result_json(const CalibrationResult& r) {
  Json doc{{"format", kCalibrationFormat}, {"name", r.name}, {"description", r.description}};
  doc["provenance"] = provenance_json(r.provenance);
  Json params = Json::array();
  for (const auto& p : r.parameters) params.push_back(parameter_json(p));
  doc["parameters"] = params;
  Json fixed = Json::array();
  for (const auto& f : r.fixed) fixed.push_back({{"name", f.name}, {"value", num(f.value)}});
  doc["fixed"] = fixed;
  doc["mass_scale"] = num(r.mass_scale);
  doc["correlation"] = correlation_json(r);
  Json targets = Json::array();
  for (const auto& t : r.targets)
    targets.push_back({{"name", t.name},
                       {"units", t.units},
                       {"weight", num(t.weight)},
                       {"measured", num(t.measured)},
                       {"achieved", num(t.achieved)},
                       {"residual", num(t.residual)},
                       {"standard_error", num(t.standard_error)}});
  doc["targets"] = targets;
  doc["objective"] = num(r.objective);
  doc["best_evaluation"] = r.best_evaluation;
  doc["best_stage"] = r.best_stage;
  doc["tests_behind_targets"] = r.tests_behind_targets;
  doc["best_mismatches"] = r.best_mismatches;
  if (r.bed) doc["bed"] = bed_json(*r.bed);
  doc["screening"] = screening_json(r.screening);
  if (r.fitting.present) doc["fitting"] = fitting_json(r.fitting);
  if (r.validation.present) doc["validation"] = validation_json(r.validation);
  if (r.refinement.present) doc["refinement"] = refinement_json(r.refinement);
  if (r.posterior.present) doc["posterior"] = posterior_json(r.posterior);
  if (r.prediction.present) doc["prediction"] = prediction_json(r.prediction);
  doc["history"] = history_json(r.history);
  return doc;
}


// Reads calibration.json with every refusal naming the file and the key's path.
class Reader {
public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw InputError(file_, 0, path, what);
  }
  static std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
  static std::string index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

  const Json& member(const Json& o, const char* key, const std::string& path) const {
    const auto it = o.find(key);
    if (it == o.end()) fail(join(path, key), "missing");
    return *it;
  }
  const Json& typed(const Json& v, Json::value_t t, const char* expected, const std::string& path) const {
    if (v.type() != t && !(t == Json::value_t::number_float && v.is_number())) {
      const std::string found = v.type_name();
      fail(path, std::string("expected ") + expected + ", found " + (found == "object" || found == "array" ? "an " : "a ") + found);
    }
    return v;
  }
  const Json& object(const Json& o, const char* key, const std::string& path) const {
    return typed(member(o, key, path), Json::value_t::object, "an object", join(path, key));
  }
  const Json& array(const Json& o, const char* key, const std::string& path) const {
    return typed(member(o, key, path), Json::value_t::array, "an array", join(path, key));
  }
  // null stands for a non-finite number (NaN: a failed evaluation, an error not computed).
  double number(const Json& v, const std::string& path) const {
    if (v.is_null()) return std::nan("");
    return typed(v, Json::value_t::number_float, "a number", path).get<double>();
  }
  double number(const Json& o, const char* key, const std::string& path) const { return number(member(o, key, path), join(path, key)); }
  double number_or(const Json& o, const char* key, const std::string& path, double fallback) const {
    return o.contains(key) ? number(o, key, path) : fallback;
  }
  int integer(const Json& o, const char* key, const std::string& path) const {
    const Json& v = member(o, key, path);
    if (!v.is_number_integer()) fail(join(path, key), "expected a whole number");
    const long long x = v.get<long long>();
    if (x < -2000000000LL || x > 2000000000LL) fail(join(path, key), "expected a whole number within +-2e9");
    return static_cast<int>(x);
  }
  int integer_or(const Json& o, const char* key, const std::string& path, int fallback) const {
    return o.contains(key) ? integer(o, key, path) : fallback;
  }
  std::string text(const Json& v, const std::string& path) const {
    return typed(v, Json::value_t::string, "a string", path).get<std::string>();
  }
  std::string text(const Json& o, const char* key, const std::string& path) const { return text(member(o, key, path), join(path, key)); }
  std::string text_or(const Json& o, const char* key, const std::string& path, const std::string& fallback = "") const {
    return o.contains(key) ? text(o, key, path) : fallback;
  }
  bool boolean(const Json& o, const char* key, const std::string& path) const {
    return typed(member(o, key, path), Json::value_t::boolean, "true or false", join(path, key)).get<bool>();
  }
  bool boolean_or(const Json& o, const char* key, const std::string& path, bool fallback) const {
    return o.contains(key) ? boolean(o, key, path) : fallback;
  }
  std::vector<std::string> texts(const Json& o, const char* key, const std::string& path) const {
    const Json& a = array(o, key, path);
    std::vector<std::string> v;
    for (std::size_t i = 0; i < a.size(); ++i) v.push_back(text(a[i], index(join(path, key), i)));
    return v;
  }
  std::vector<double> numbers(const Json& o, const char* key, const std::string& path) const {
    const Json& a = array(o, key, path);
    std::vector<double> v;
    for (std::size_t i = 0; i < a.size(); ++i) v.push_back(number(a[i], index(join(path, key), i)));
    return v;
  }
  std::vector<NamedValue> named_values(const Json& o, const char* key, const std::string& path) const {
    std::vector<NamedValue> v;
    if (!o.contains(key)) return v;
    const Json& m = object(o, key, path);
    for (auto it = m.begin(); it != m.end(); ++it) v.push_back({it.key(), number(it.value(), join(join(path, key), it.key()))});
    return v;
  }

private:
  std::string file_;
};

// "AB" -> {1, 1}, "A^2" -> {2, 0}, "1" -> {0, 0}: the doe term labels (doe/model_terms.hpp),
// for files that do not carry the powers.
std::vector<int> term_powers(const std::string& label, std::size_t active, const Reader& r, const std::string& path) {
  std::vector<int> p(active, 0);
  if (label == "1") return p;
  std::size_t k = 0;
  while (k < label.size()) {
    const int j = doe::factor_index(label[k]);
    if (j < 0 || static_cast<std::size_t>(j) >= active)
      r.fail(path, "term \"" + label + "\" names no active parameter (" + std::to_string(active) + " active)");
    ++k;
    int power = 1;
    if (k < label.size() && label[k] == '^') {
      const std::size_t from = ++k;
      while (k < label.size() && label[k] >= '0' && label[k] <= '9') ++k;
      if (k == from || k - from > 2) r.fail(path, "term \"" + label + "\": a power of one or two digits after '^' expected");
      power = std::stoi(label.substr(from, k - from));
    }
    p[static_cast<std::size_t>(j)] += power;
  }
  return p;
}

CalibrationProvenance read_provenance(const Reader& r, const Json& doc) {
  const std::string P = "provenance";
  const Json& pv = r.object(doc, "provenance", "");
  CalibrationProvenance p;
  p.dataset = r.text(pv, "dataset", P);
  p.dataset_name = r.text_or(pv, "dataset_name", P);
  p.dataset_sha256 = r.text(pv, "dataset_sha256", P);
  p.spec_file = r.text_or(pv, "spec_file", P);
  p.spec_sha256 = r.text_or(pv, "spec_sha256", P);
  p.spec_text = r.text_or(pv, "spec", P);
  p.bpmcal_version = r.text(pv, "bpmcal_version", P);
  p.seed = r.text(pv, "seed", P);
  p.tests_per_evaluation = r.integer(pv, "tests_per_evaluation", P);
  p.validation_seed = r.text_or(pv, "validation_seed", P);
  p.validation_tests_per_candidate = r.integer_or(pv, "validation_tests_per_candidate", P, 0);
  p.validation_evaluations = r.integer_or(pv, "validation_evaluations", P, 0);
  p.templates = r.text(pv, "templates", P);
  p.evaluations = r.integer(pv, "evaluations", P);
  p.virtual_tests_simulated = r.integer(pv, "virtual_tests_simulated", P);
  p.bed_tests_simulated = r.integer_or(pv, "bed_tests_simulated", P, 0);
  p.tests_in_store_at_start = r.integer_or(pv, "tests_in_store_at_start", P, 0);
  p.ranks = r.integer(pv, "ranks", P);
  p.date = r.text(pv, "date", P);
  if (pv.contains("run_time_s") && !pv["run_time_s"].is_null()) p.run_time_s = r.number(pv, "run_time_s", P);
  return p;
}

ParameterResult read_parameter(const Reader& r, const Json& o, const std::string& at) {
  ParameterResult p;
  p.name = r.text(o, "name", at);
  p.units = r.text(o, "units", at);
  p.value = r.number(o, "value", at);
  p.coded = r.number(o, "coded", at);
  p.low = r.number(o, "low", at);
  p.high = r.number(o, "high", at);
  p.scale = r.text(o, "scale", at);
  p.active = r.boolean(o, "active", at);
  p.screening = r.text(o, "screening", at);
  p.standard_error = r.number(o, "standard_error", at);
  p.identifiable = r.boolean(o, "identifiable", at);
  p.rocks_factor = r.number_or(o, "rocks_factor_for_10_percent", at, std::nan(""));
  p.at_range_end = r.text_or(o, "at_range_end", at);
  if (o.contains("depends_on")) {
    p.dependence_known = true;
    p.fixed_range_error = r.number(o, "fixed_range_error", at);
    const Json& deps = r.array(o, "depends_on", at);
    for (std::size_t i = 0; i < deps.size(); ++i) {
      const std::string dat = Reader::index(at + ".depends_on", i);
      p.depends_on.push_back({r.text(deps[i], "parameter", dat), r.number(deps[i], "coded_per_coded", dat),
                              r.number(deps[i], "at_low", dat), r.number(deps[i], "at_high", dat)});
    }
  }
  return p;
}

void read_correlation(const Reader& r, const Json& doc, CalibrationResult& c) {
  if (!doc.contains("correlation")) return;
  const std::string C = "correlation";
  const Json& cor = r.object(doc, "correlation", "");
  c.correlation_parameters = r.texts(cor, "parameters", C);
  const Json& m = r.array(cor, "matrix", C);
  for (std::size_t i = 0; i < m.size(); ++i) {
    const std::string at = Reader::index("correlation.matrix", i);
    r.typed(m[i], Json::value_t::array, "an array", at);
    if (m[i].size() != c.correlation_parameters.size())
      r.fail(at, "expected " + std::to_string(c.correlation_parameters.size()) + " entries, one per correlation parameter");
    std::vector<double> row;
    for (std::size_t j = 0; j < m[i].size(); ++j) row.push_back(r.number(m[i][j], Reader::index(at, j)));
    c.correlation.push_back(std::move(row));
  }
  if (!c.correlation.empty() && c.correlation.size() != c.correlation_parameters.size())
    r.fail("correlation.matrix", "expected " + std::to_string(c.correlation_parameters.size()) + " rows");
  c.correlation_note = r.text_or(cor, "note", C);
  if (!cor.contains("ridges")) return;
  const Json& ridges = r.array(cor, "ridges", C);
  for (std::size_t i = 0; i < ridges.size(); ++i) {
    const std::string at = Reader::index("correlation.ridges", i);
    const Json& o = ridges[i];
    c.ridges.push_back({r.text(o, "a", at), r.text(o, "b", at), r.number(o, "correlation", at), r.number(o, "exponent", at),
                        r.number(o, "value", at), r.number(o, "relative_standard_error", at),
                        r.number(o, "relative_standard_error_a", at), r.number(o, "relative_standard_error_b", at)});
  }
}

TargetResult read_target(const Reader& r, const Json& o, const std::string& at) {
  TargetResult t;
  t.name = r.text(o, "name", at);
  if (!parse_target(t.name, t.kind)) r.fail(at + ".name", "\"" + t.name + "\" is not a target (" + target_names() + ")");
  t.units = r.text(o, "units", at);
  t.weight = r.number(o, "weight", at);
  t.measured = r.number(o, "measured", at);
  t.achieved = r.number(o, "achieved", at);
  t.residual = r.number(o, "residual", at);
  t.standard_error = r.number(o, "standard_error", at);
  return t;
}

BedResultSection read_bed(const Reader& r, const Json& b) {
  const std::string B = "bed";
  BedResultSection s;
  s.spec = r.text(b, "spec", B);
  s.dataset = r.text(b, "dataset", B);
  s.dataset_sha256 = r.text(b, "dataset_sha256", B);
  s.record = r.text(b, "record", B);
  s.best_dir = r.text(b, "best_dir", B);
  s.energy_J_kg = r.number(b, "energy_J_kg", B);
  s.measured_t10_percent = r.number(b, "measured_t10_percent", B);
  s.simulated_t10_percent = r.number(b, "simulated_t10_percent", B);
  s.energy_reached = r.boolean(b, "energy_reached", B);
  s.simulated_energy_J_kg = r.number(b, "simulated_energy_J_kg", B);
  s.t10_reference_mm = r.number(b, "t10_reference_mm", B);
  s.force_distance = r.number(b, "force_distance", B);
  s.product_distance = r.number(b, "product_distance", B);
  s.broken_bonds = r.integer(b, "broken_bonds", B);
  s.bonds = r.integer(b, "bonds", B);
  s.strains = r.numbers(b, "strains", B);
  s.measured_force_N = r.numbers(b, "measured_force_N", B);
  s.simulated_force_N = r.numbers(b, "simulated_force_N", B);
  s.sieves_mm = r.numbers(b, "sieves_mm", B);
  s.measured_passing_percent = r.numbers(b, "measured_passing_percent", B);
  s.simulated_passing_percent = r.numbers(b, "simulated_passing_percent", B);
  return s;
}

ScreeningSummary read_screening(const Reader& r, const Json& sc) {
  const std::string S = "screening";
  ScreeningSummary s;
  s.ran = r.boolean(sc, "ran", S);
  s.design = r.text(sc, "design", S);
  const Json& resp = r.array(sc, "responses", S);
  for (std::size_t i = 0; i < resp.size(); ++i) {
    const std::string at = Reader::index("screening.responses", i);
    ResponseSummary x;
    x.response = r.text(resp[i], "response", at);
    x.lenth_margin = r.number(resp[i], "lenth_margin", at);
    x.substituted_runs = r.integer(resp[i], "substituted_runs", at);
    x.substituted_by = r.text_or(resp[i], "substituted_by", at);
    const Json& me = r.object(resp[i], "main_effects", at);
    for (auto it = me.begin(); it != me.end(); ++it)
      x.main_effects.emplace_back(it.key(), r.number(it.value(), at + ".main_effects." + it.key()));
    s.responses.push_back(std::move(x));
  }
  s.min_effect = r.number_or(sc, "min_effect", S, 0.0);
  if (sc.contains("weighted_effects")) {
    const Json& we = r.object(sc, "weighted_effects", S);
    for (auto it = we.begin(); it != we.end(); ++it) {
      const std::string at = "screening.weighted_effects." + it.key();
      s.weighted_effects.push_back({it.key(), r.number(it.value(), "total", at), r.number(it.value(), "unexplained", at),
                                    r.boolean(it.value(), "active", at),
                                    r.number_or(it.value(), "bootstrap_fraction", at, std::nan(""))});
    }
  }
  s.bootstrap_resamples = r.integer_or(sc, "bootstrap_resamples", S, 0);
  if (sc.contains("bootstrap_sets")) {
    const Json& sets = r.array(sc, "bootstrap_sets", S);
    for (std::size_t i = 0; i < sets.size(); ++i) {
      const std::string at = Reader::index("screening.bootstrap_sets", i);
      s.bootstrap_sets.emplace_back(r.texts(sets[i], "active", at), r.number(sets[i], "fraction", at));
    }
  }
  return s;
}

FittingSummary read_fitting(const Reader& r, const Json& fi, const CalibrationResult& c) {
  const std::string F = "fitting";
  FittingSummary f;
  f.present = true;
  f.direct_search = r.boolean(fi, "direct_search", F);
  f.min_r2 = r.number_or(fi, "min_r2", F, std::nan(""));
  f.note = r.text(fi, "note", F);
  f.active = r.texts(fi, "active", F);
  for (std::size_t i = 0; i < f.active.size(); ++i)
    if (!c.parameter(f.active[i])) r.fail(Reader::index("fitting.active", i), "\"" + f.active[i] + "\" is not one of the parameters");
  const Json& rounds = r.array(fi, "rounds", F);
  for (std::size_t i = 0; i < rounds.size(); ++i) {
    const std::string at = Reader::index("fitting.rounds", i);
    const Json& o = rounds[i];
    f.rounds.push_back({r.integer(o, "iteration", at), r.text(o, "method", at), r.number(o, "radius", at),
                        r.number(o, "predicted", at), r.number(o, "achieved", at), r.integer(o, "evaluation", at),
                        r.boolean(o, "improved", at)});
  }
  const Json& sur = r.array(fi, "surrogates", F);
  for (std::size_t i = 0; i < sur.size(); ++i) {
    const std::string at = Reader::index("fitting.surrogates", i);
    SurrogateSummary m;
    m.target = r.text(sur[i], "target", at);
    m.r2 = r.number(sur[i], "r2", at);
    m.r2_pred = r.number(sur[i], "r2_pred", at);
    m.points = r.integer(sur[i], "points", at);
    m.order = r.text_or(sur[i], "order", at);
    const Json& terms = r.array(sur[i], "terms", at);
    for (std::size_t k = 0; k < terms.size(); ++k) {
      const std::string tat = Reader::index(at + ".terms", k);
      SurrogateTerm t;
      t.label = r.text(terms[k], "term", tat);
      t.powers = term_powers(t.label, f.active.size(), r, tat + ".term");
      t.coef = r.number(terms[k], "coef", tat);
      m.terms.push_back(std::move(t));
    }
    f.surrogates.push_back(std::move(m));
  }
  return f;
}

PredictionCheck read_prediction(const Reader& r, const Json& pr) {
  const std::string P = "prediction";
  PredictionCheck p;
  p.present = true;
  p.ran = r.boolean(pr, "ran", P);
  p.message = r.text_or(pr, "message", P);
  p.seed = r.text_or(pr, "seed", P);
  p.tests = r.integer(pr, "tests", P);
  p.valid = r.integer_or(pr, "valid", P, 0);
  p.broken = r.integer_or(pr, "broken", P, 0);
  p.verdict = r.text_or(pr, "verdict", P);
  const Json& rows = r.array(pr, "comparisons", P);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string at = Reader::index("prediction.comparisons", i);
    const Json& o = rows[i];
    PredictionComparison c;
    c.quantity = r.text(o, "quantity", at);
    c.units = r.text(o, "units", at);
    c.tolerance = r.number(o, "tolerance", at);
    c.lab = r.number(o, "lab", at);
    c.lab_se = r.number(o, "lab_standard_error", at);
    c.lab_n = r.integer(o, "lab_rocks", at);
    c.virtual_value = r.number(o, "virtual", at);
    c.virtual_se = r.number(o, "virtual_standard_error", at);
    c.virtual_n = r.integer(o, "virtual_rocks", at);
    c.difference = r.number(o, "difference", at);
    c.difference_se = r.number(o, "difference_standard_error", at);
    c.verdict = r.text(o, "verdict", at);
    if (c.verdict != "passes" && c.verdict != "fails" && c.verdict != "undecided")
      r.fail(at + ".verdict", "expected \"passes\", \"fails\" or \"undecided\", found \"" + c.verdict + "\"");
    c.within = r.boolean_or(o, "within_tolerance", at, std::abs(c.difference) <= c.tolerance);
    c.virtual_rocks_to_decide = r.integer_or(o, "virtual_rocks_to_decide", at, 0);
    c.lab_limited = r.boolean_or(o, "lab_limited", at, false);
    p.comparisons.push_back(std::move(c));
  }
  return p;
}

SurfaceSummary read_surface(const Reader& r, const Json& su) {
  const std::string S = "validation.surface";
  SurfaceSummary s;
  s.present = true;
  s.enabled = r.boolean_or(su, "enabled", S, true);
  s.computed = r.boolean(su, "computed", S);
  s.used = r.boolean(su, "used", S);
  s.reason = r.text(su, "reason", S);
  s.points = r.integer(su, "points", S);
  s.tie_break = r.number_or(su, "tie_break", S, 0.0);
  s.scatter_log = r.number_or(su, "scatter_log", S, std::nan(""));
  s.scatter_objective = r.number_or(su, "scatter_objective", S, std::nan(""));
  s.predicted_objective = r.number(su, "predicted_objective", S);
  s.candidate_predicted_objective = r.number_or(su, "candidate_predicted_objective", S, std::nan(""));
  s.pooled_objective = r.number(su, "pooled_objective", S);
  s.candidate_evaluation = r.integer(su, "candidate_evaluation", S);
  s.candidate_pooled_objective = r.number(su, "candidate_pooled_objective", S);
  return s;
}

ValidationSummary read_validation(const Reader& r, const Json& va) {
  const std::string V = "validation";
  ValidationSummary v;
  v.present = true;
  v.ran = r.boolean(va, "ran", V);
  v.tests_per_candidate = r.integer(va, "tests_per_candidate", V);
  const Json& cands = r.array(va, "candidates", V);
  for (std::size_t i = 0; i < cands.size(); ++i) {
    const std::string at = Reader::index("validation.candidates", i);
    const Json& o = cands[i];
    v.candidates.push_back({r.integer(o, "evaluation", at), r.text(o, "stage", at), r.number(o, "plan_objective", at),
                            r.number(o, "validation_objective", at), r.number(o, "pooled_objective", at),
                            r.boolean(o, "chosen", at), r.integer_or(o, "model", at, 0)});
  }
  if (va.contains("models")) {
    const Json& ms = r.array(va, "models", V);
    for (std::size_t i = 0; i < ms.size(); ++i) {
      const std::string at = Reader::index("validation.models", i);
      v.models.push_back({r.texts(ms[i], "active", at), r.number(ms[i], "bootstrap_fraction", at),
                          r.number(ms[i], "best_pooled_objective", at), r.boolean(ms[i], "chosen", at)});
    }
  }
  if (va.contains("surface")) v.surface = read_surface(r, r.object(va, "surface", V));
  return v;
}

RefinementSummary read_refinement(const Reader& r, const Json& re) {
  const std::string R = "refinement";
  RefinementSummary s;
  s.present = true;
  s.ran = r.boolean(re, "ran", R);
  s.summary = r.text(re, "summary", R);
  s.start_objective = r.number(re, "start_objective", R);
  s.end_objective = r.number(re, "end_objective", R);
  s.covariance = r.boolean(re, "covariance", R);
  if (!re.contains("jacobian")) return s;
  const std::string J = "refinement.jacobian";
  const Json& jb = r.object(re, "jacobian", R);
  s.jacobian_method = r.text(jb, "method", J);
  s.jacobian_points = r.integer(jb, "points", J);
  s.jacobian_radius = r.number(jb, "radius_coded", J);
  s.jacobian_radius_requested = r.number_or(jb, "radius_requested", J, 0.0);
  s.jacobian_scatter = r.number(jb, "scatter_standard_errors", J);
  s.central_standard_errors = r.named_values(jb, "central_difference_standard_errors", J);
  s.region_points = r.integer_or(jb, "region_points", J, 0);
  s.near_standard_errors = r.named_values(jb, "near_standard_errors", J);
  s.region_standard_errors = r.named_values(jb, "region_standard_errors", J);
  return s;
}

std::vector<std::vector<double>> read_matrix(const Reader& r, const Json& o, const char* key, const std::string& path) {
  std::vector<std::vector<double>> m;
  const Json& a = r.array(o, key, path);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string at = Reader::index(Reader::join(path, key), i);
    r.typed(a[i], Json::value_t::array, "an array", at);
    std::vector<double> row;
    for (std::size_t j = 0; j < a[i].size(); ++j) row.push_back(r.number(a[i][j], Reader::index(at, j)));
    m.push_back(std::move(row));
  }
  return m;
}

PosteriorSection read_posterior(const Reader& r, const Json& po) {
  const std::string P = "posterior";
  PosteriorSection p;
  p.present = true;
  p.ran = r.boolean(po, "ran", P);
  p.message = r.text(po, "message", P);
  const Json& em = r.array(po, "emulators", P);
  for (std::size_t i = 0; i < em.size(); ++i) {
    const std::string at = Reader::index("posterior.emulators", i);
    p.emulators.push_back({r.text(em[i], "target", at), r.integer(em[i], "points", at), r.number(em[i], "predicted_r2", at),
                           r.integer_or(em[i], "interior_points", at, 0),
                           r.number_or(em[i], "interior_predicted_r2", at, std::nan("")),
                           r.number_or(em[i], "independent_noise_fraction", at, std::nan(""))});
  }
  const Json& params = r.array(po, "parameters", P);
  for (std::size_t i = 0; i < params.size(); ++i) {
    const std::string at = Reader::index("posterior.parameters", i);
    const Json& q = params[i];
    p.parameters.push_back({r.text(q, "name", at), r.text(q, "units", at), r.number(q, "median", at), r.number(q, "lower95", at),
                            r.number(q, "upper95", at), r.number(q, "prior_fraction", at), r.boolean(q, "not_identified", at)});
  }
  p.correlation = read_matrix(r, po, "correlation", P);
  const Json& dirs = r.array(po, "directions", P);
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const std::string at = Reader::index("posterior.directions", i);
    p.directions.push_back({r.text(dirs[i], "text", at), r.named_values(dirs[i], "exponents", at),
                            r.number(dirs[i], "relative_half_width95", at), r.number(dirs[i], "prior_fraction", at),
                            r.boolean(dirs[i], "not_identified", at)});
  }
  p.information_targets = r.texts(po, "information_targets", P);
  p.sensitivity = read_matrix(r, po, "sensitivity", P);
  p.variance_reduction = read_matrix(r, po, "variance_reduction", P);
  p.samples = r.integer(po, "samples", P);
  p.added_evaluations = r.integer(po, "added_evaluations", P);
  p.acceptance_rate = r.number(po, "acceptance_rate", P);
  p.max_r_hat = r.number(po, "max_r_hat", P);
  // Files written before the identification block have none of it.
  if (po.contains("combinations")) {
    const Json& cs = r.array(po, "combinations", P);
    for (std::size_t i = 0; i < cs.size(); ++i) {
      const std::string at = Reader::index("posterior.combinations", i);
      p.combinations.push_back({r.text(cs[i], "label", at), r.text(cs[i], "text", at), r.named_values(cs[i], "exponents", at),
                                r.texts(cs[i], "linear", at), r.number(cs[i], "median", at), r.number(cs[i], "lower95", at), r.number(cs[i], "upper95", at),
                                r.number(cs[i], "relative_half_width95", at), r.number_or(cs[i], "lab_floor_half_width95", at, std::nan(""))});
    }
    p.r_hat = r.named_values(po, "r_hat", P);
    p.effective_sample_size = r.named_values(po, "effective_sample_size", P);
    p.min_effective_sample_size = r.number(po, "min_effective_sample_size", P);
    p.floor_max_r_hat = r.number_or(po, "floor_max_r_hat", P, std::nan(""));
  }
  // Files written before the anchor have none.
  if (po.contains("anchor")) {
    p.anchor_tests = r.integer(po, "anchor_tests", P);
    const Json& as = r.array(po, "anchor", P);
    for (std::size_t i = 0; i < as.size(); ++i) {
      const std::string at = Reader::index("posterior.anchor", i);
      p.anchor.push_back({r.text(as[i], "target", at), r.boolean(as[i], "used", at), r.number(as[i], "batch_ln", at),
                          r.number(as[i], "fresh_ln", at), r.number(as[i], "fresh_se_ln", at), r.number(as[i], "prior_se_ln", at),
                          r.number(as[i], "offset_ln", at), r.number(as[i], "offset_se_ln", at)});
    }
  }
  return p;
}

std::vector<HistoryEntry> read_history(const Reader& r, const Json& doc) {
  std::vector<HistoryEntry> h;
  const Json& hist = r.array(doc, "history", "");
  for (std::size_t i = 0; i < hist.size(); ++i) {
    const std::string at = Reader::index("history", i);
    HistoryEntry e;
    e.evaluation = r.integer(hist[i], "evaluation", at);
    e.stage = r.text(hist[i], "stage", at);
    e.objective = r.number(hist[i], "objective", at);
    if (hist[i].contains("parameters")) e.parameters = r.numbers(hist[i], "parameters", at);
    h.push_back(std::move(e));
  }
  return h;
}

CalibrationResult read_result(const Reader& r, const Json& doc) {
  r.typed(doc, Json::value_t::object, "an object (the output of bpmcal calibrate)", "document");
  const std::string format = r.text(doc, "format", "");
  if (format.rfind("bpmcal calibration ", 0) != 0)
    r.fail("format", std::string("expected \"") + kCalibrationFormat + "\", found \"" + format + "\"");
  CalibrationResult c;
  c.name = r.text(doc, "name", "");
  c.description = r.text_or(doc, "description", "");
  c.provenance = read_provenance(r, doc);
  const Json& params = r.array(doc, "parameters", "");
  for (std::size_t i = 0; i < params.size(); ++i) c.parameters.push_back(read_parameter(r, params[i], Reader::index("parameters", i)));
  if (doc.contains("fixed")) {
    const Json& fx = r.array(doc, "fixed", "");
    for (std::size_t i = 0; i < fx.size(); ++i) {
      const std::string at = Reader::index("fixed", i);
      c.fixed.push_back({r.text(fx[i], "name", at), r.number(fx[i], "value", at)});
    }
  }
  c.mass_scale = r.number(doc, "mass_scale", "");
  read_correlation(r, doc, c);
  const Json& targets = r.array(doc, "targets", "");
  for (std::size_t i = 0; i < targets.size(); ++i) c.targets.push_back(read_target(r, targets[i], Reader::index("targets", i)));
  c.objective = r.number(doc, "objective", "");
  c.best_evaluation = r.integer(doc, "best_evaluation", "");
  c.best_stage = r.text_or(doc, "best_stage", "");
  c.tests_behind_targets = r.integer_or(doc, "tests_behind_targets", "", 0);
  c.best_mismatches = r.integer_or(doc, "best_mismatches", "", 0);
  if (doc.contains("bed")) c.bed = read_bed(r, r.object(doc, "bed", ""));
  if (doc.contains("screening")) c.screening = read_screening(r, r.object(doc, "screening", ""));
  if (doc.contains("fitting")) c.fitting = read_fitting(r, r.object(doc, "fitting", ""), c);
  if (doc.contains("validation")) c.validation = read_validation(r, r.object(doc, "validation", ""));
  if (doc.contains("refinement")) c.refinement = read_refinement(r, r.object(doc, "refinement", ""));
  if (doc.contains("posterior")) c.posterior = read_posterior(r, r.object(doc, "posterior", ""));
  if (doc.contains("prediction")) c.prediction = read_prediction(r, r.object(doc, "prediction", ""));
  c.history = read_history(r, doc);
  return c;
}

}  // namespace

double SurrogateSummary::predict(const std::vector<double>& u) const {
  double s = 0.0;
  for (const auto& t : terms) {
    double m = t.coef;
    for (std::size_t j = 0; j < t.powers.size() && j < u.size(); ++j)
      for (int p = 0; p < t.powers[j]; ++p) m *= u[j];
    s += m;
  }
  return s;
}

const ParameterResult* CalibrationResult::parameter(const std::string& n) const {
  for (const auto& p : parameters)
    if (p.name == n) return &p;
  return nullptr;
}

bool CalibrationResult::history_has_parameters() const {
  if (history.empty()) return false;
  for (const auto& h : history)
    if (h.parameters.size() != parameters.size()) return false;
  return true;
}

std::string history_column(const std::string& name, const std::string& units) {
  if (units.empty() || units == "-") return name + "_1";
  if (units == "%") return name + "_pct";
  std::string u;
  for (char ch : units) u += ch == '/' ? std::string("_per_") : std::string(1, ch);
  return name + "_" + u;
}

std::string calibration_json_text(const CalibrationResult& r) {
  // replace: a stray byte in a user's text (a description) must not make the result unwritable.
  return json_text(result_json(r));
}

void write_calibration_json(const std::filesystem::path& file, const CalibrationResult& r) {
  io::write_file_atomic(file, calibration_json_text(r));
}

CalibrationResult parse_calibration_json(const std::string& text, const std::string& file) {
  Json doc;
  try {
    doc = Json::parse(text);
  } catch (const Json::parse_error& e) {
    // nlohmann's message carries the byte offset; one line with the file is what a user needs.
    throw InputError(file, 0, "", std::string("not valid JSON: ") + e.what());
  }
  return read_result(Reader(file), doc);
}

CalibrationResult read_calibration_json(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), 0, "", "cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_calibration_json(text.str(), file.string());
}

}  // namespace bpmcal::calib
