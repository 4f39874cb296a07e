#include "reports/campaign_adapter.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "calibration/util/input_error.hpp"
#include "doe/factor.hpp"
#include "reports/json_value.hpp"

namespace bpmcal::reports {
namespace {

namespace fs = std::filesystem;
using Type = JsonValue::Type;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw InputError(p.string(), 0, "", "cannot be read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Typed access with "file:line: key.path: expected ..., found ..." errors.
class Reader {
public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const JsonValue& at, const std::string& path, const std::string& what) const {
    throw InputError(file_, at.line, path, what);
  }

  const JsonValue& member(const JsonValue& obj, const std::string& key, const std::string& path) const {
    const JsonValue* v = obj.find(key);
    if (!v) fail(obj, join(path, key), "missing (expected in a bpmcal calibration file)");
    return *v;
  }
  const JsonValue& typed(const JsonValue& v, Type type, const std::string& path) const {
    if (v.type != type) {
      fail(v, path, std::string("expected ") + json_type_name(type) + ", found " + json_type_name(v.type));
    }
    return v;
  }
  const JsonValue& object(const JsonValue& obj, const std::string& key, const std::string& path) const {
    return typed(member(obj, key, path), Type::object, join(path, key));
  }
  const JsonValue& array(const JsonValue& obj, const std::string& key, const std::string& path) const {
    return typed(member(obj, key, path), Type::array, join(path, key));
  }
  // The writer puts NaN and infinities as null: read null as NaN.
  double number(const JsonValue& v, const std::string& path) const {
    if (v.is_null()) return std::nan("");
    return typed(v, Type::number, path).number;
  }
  double number(const JsonValue& obj, const std::string& key, const std::string& path) const {
    return number(member(obj, key, path), join(path, key));
  }
  int integer(const JsonValue& obj, const std::string& key, const std::string& path) const {
    const JsonValue& v = typed(member(obj, key, path), Type::number, join(path, key));
    if (v.number != std::floor(v.number) || std::abs(v.number) > 2e9) fail(v, join(path, key), "expected a whole number");
    return static_cast<int>(v.number);
  }
  std::string text(const JsonValue& obj, const std::string& key, const std::string& path) const {
    return typed(member(obj, key, path), Type::string, join(path, key)).text;
  }
  bool boolean(const JsonValue& obj, const std::string& key, const std::string& path) const {
    return typed(member(obj, key, path), Type::boolean, join(path, key)).boolean;
  }

  static std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
  static std::string index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

private:
  std::string file_;
};

// "AB" -> {1, 1}, "A^2" -> {2, 0}, "1" -> {0, 0}: the doe term labels (doe/model_terms.hpp),
// letters A, B, ... (I skipped) for the active parameters in order.
std::vector<int> term_powers(const std::string& label, std::size_t active, const Reader& r, const JsonValue& at,
                             const std::string& path) {
  std::vector<int> p(active, 0);
  if (label == "1") return p;
  std::size_t k = 0;
  while (k < label.size()) {
    const int j = doe::factor_index(label[k]);
    if (j < 0 || static_cast<std::size_t>(j) >= active) {
      r.fail(at, path, "term \"" + label + "\" names no active parameter (" + std::to_string(active) + " active)");
    }
    ++k;
    int power = 1;
    if (k < label.size() && label[k] == '^') {
      ++k;
      const std::size_t from = k;
      while (k < label.size() && label[k] >= '0' && label[k] <= '9') ++k;
      if (k == from) r.fail(at, path, "term \"" + label + "\": a power after '^' expected");
      power = std::stoi(label.substr(from, k - from));
    }
    p[static_cast<std::size_t>(j)] += power;
  }
  return p;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (char c : line) {
    if (c == ',') {
      cells.push_back(cell);
      cell.clear();
    } else if (c != '\r') {
      cell += c;
    }
  }
  cells.push_back(cell);
  return cells;
}

double csv_number(const std::string& cell, const fs::path& file, long line, const std::string& column) {
  if (cell == "nan" || cell == "-nan" || cell.empty()) return std::nan("");
  double v = 0;
  const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (r.ec != std::errc() || r.ptr != cell.data() + cell.size()) {
    throw InputError(file.string(), line, column, "expected a number, found \"" + cell + "\"");
  }
  return v;
}

// history.csv: evaluation,stage,objective,<param>_<unit>...,<target>_<unit>...,mass_scale_1. The
// parameter columns are matched by name and unit ("-" written as "1").
void read_history_csv(const fs::path& file, CampaignView& c) {
  std::ifstream in(file);
  if (!in) return;
  std::string line;
  if (!std::getline(in, line)) return;
  const std::vector<std::string> header = split_csv_line(line);
  std::vector<std::size_t> column;
  for (const auto& p : c.parameters) {
    const std::string want = p.name + "_" + (p.units == "-" ? std::string("1") : p.units);
    std::size_t at = header.size();
    for (std::size_t k = 0; k < header.size(); ++k) {
      if (header[k] == want) at = k;
    }
    if (at == header.size()) throw InputError(file.string(), 1, want, "column missing (a parameter of calibration.json)");
    column.push_back(at);
  }
  if (header.empty() || header[0] != "evaluation") throw InputError(file.string(), 1, "evaluation", "expected as the first column");
  long lineno = 1;
  std::size_t matched = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    const std::vector<std::string> cells = split_csv_line(line);
    if (cells.size() != header.size()) {
      throw InputError(file.string(), lineno, "", std::to_string(cells.size()) + " cells, the header has " +
                                                      std::to_string(header.size()));
    }
    const double e = csv_number(cells[0], file, lineno, "evaluation");
    for (auto& h : c.history) {
      if (h.evaluation != e) continue;
      h.parameters.clear();
      for (std::size_t j = 0; j < column.size(); ++j) {
        h.parameters.push_back(csv_number(cells[column[j]], file, lineno, header[column[j]]));
      }
      ++matched;
    }
  }
  if (matched != c.history.size()) {
    throw InputError(file.string(), 0, "evaluation", std::to_string(matched) + " of the " + std::to_string(c.history.size()) +
                                                         " evaluations of calibration.json found; the files belong to different runs");
  }
  c.history_has_parameters = true;
}

}  // namespace

double SurrogateView::predict(const std::vector<double>& u) const {
  double v = 0;
  for (const auto& t : terms) {
    double m = t.coef;
    for (std::size_t j = 0; j < t.powers.size() && j < u.size(); ++j) {
      for (int k = 0; k < t.powers[j]; ++k) m *= u[j];
    }
    v += m;
  }
  return v;
}

const CampaignParameter* CampaignView::parameter(const std::string& n) const {
  for (const auto& p : parameters) {
    if (p.name == n) return &p;
  }
  return nullptr;
}

double natural_of(const CampaignParameter& p, double c) {
  const double t = (c + 1.0) / 2.0;
  if (p.scale == "log" && p.low > 0 && p.high > 0) return std::exp(std::log(p.low) + t * (std::log(p.high) - std::log(p.low)));
  return p.low + t * (p.high - p.low);
}

double coded_of(const CampaignParameter& p, double v) {
  if (p.scale == "log" && p.low > 0 && p.high > 0 && v > 0) {
    return 2.0 * (std::log(v) - std::log(p.low)) / (std::log(p.high) - std::log(p.low)) - 1.0;
  }
  return 2.0 * (v - p.low) / (p.high - p.low) - 1.0;
}

double surrogate_objective(const CampaignView& c, const std::vector<double>& u) {
  // calibration/calibrate: r = (exp(ln-prediction) - measured) / measured, or the distance itself
  // (never below 0) for the distances (strength_distance, bed_force_curve, bed_product_curve); objective = sum of w r^2.
  double obj = 0;
  for (const auto& t : c.targets) {
    const SurrogateView* s = nullptr;
    for (const auto& m : c.surrogates) {
      if (m.target == t.name) s = &m;
    }
    if (!s) return std::nan("");
    const double pred = s->predict(u);
    const double r = is_distance_target(t.name) ? std::max(0.0, pred) : (std::exp(pred) - t.measured) / t.measured;
    obj += t.weight * r * r;
  }
  return obj;
}

CampaignView read_campaign(const fs::path& folder) {
  if (!fs::is_directory(folder)) {
    throw InputError(folder.string(), 0, "--campaign", "not a folder (expected the output folder of bpmcal calibrate)");
  }
  const fs::path file = folder / "calibration.json";
  if (!fs::exists(file)) {
    throw InputError(file.string(), 0, "--campaign", "missing: not the output folder of bpmcal calibrate");
  }
  const std::string f = file.string();
  const JsonValue doc = parse_json(read_text(file), f);
  const Reader r(f);
  r.typed(doc, Type::object, "document");
  const std::string format = r.text(doc, "format", "");
  if (format.rfind("bpmcal calibration ", 0) != 0) {
    r.fail(*doc.find("format"), "format", "expected \"bpmcal calibration 1\", found \"" + format + "\"");
  }
  CampaignView c;
  c.source = folder.string();
  c.name = r.text(doc, "name", "");
  if (doc.find("description")) c.description = r.text(doc, "description", "");

  const JsonValue& pv = r.object(doc, "provenance", "");
  const std::string P = "provenance";
  c.dataset = r.text(pv, "dataset", P);
  if (pv.find("dataset_name")) c.dataset_name = r.text(pv, "dataset_name", P);
  c.dataset_sha256 = r.text(pv, "dataset_sha256", P);
  if (pv.find("spec_file")) c.spec_file = r.text(pv, "spec_file", P);
  if (pv.find("spec_sha256")) c.spec_sha256 = r.text(pv, "spec_sha256", P);
  if (pv.find("spec")) c.spec_text = r.text(pv, "spec", P);
  c.bpmcal_version = r.text(pv, "bpmcal_version", P);
  c.seed = r.text(pv, "seed", P);
  c.tests_per_evaluation = r.integer(pv, "tests_per_evaluation", P);
  c.templates = r.text(pv, "templates", P);
  c.evaluations = r.integer(pv, "evaluations", P);
  c.virtual_tests_simulated = r.integer(pv, "virtual_tests_simulated", P);
  if (pv.find("tests_in_store_at_start")) c.tests_in_store_at_start = r.integer(pv, "tests_in_store_at_start", P);
  c.ranks = r.integer(pv, "ranks", P);
  c.date = r.text(pv, "date", P);
  for (const char* key : {"run_time_s", "wall_time_s", "wall_s"}) {
    if (pv.find(key)) c.run_time_s = r.number(pv, key, P);
  }

  const JsonValue& params = r.array(doc, "parameters", "");
  for (std::size_t i = 0; i < params.items.size(); ++i) {
    const std::string at = Reader::index("parameters", i);
    const JsonValue& o = r.typed(params.items[i], Type::object, at);
    CampaignParameter p;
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
    if (o.find("rocks_factor_for_10_percent")) p.rocks_factor = r.number(o, "rocks_factor_for_10_percent", at);
    c.parameters.push_back(std::move(p));
  }
  if (const JsonValue* fx = doc.find("fixed")) {
    r.typed(*fx, Type::array, "fixed");
    for (std::size_t i = 0; i < fx->items.size(); ++i) {
      const std::string at = Reader::index("fixed", i);
      const JsonValue& o = r.typed(fx->items[i], Type::object, at);
      c.fixed.emplace_back(r.text(o, "name", at), r.number(o, "value", at));
    }
  }
  c.mass_scale = r.number(doc, "mass_scale", "");
  if (const JsonValue* cor = doc.find("correlation")) {
    r.typed(*cor, Type::object, "correlation");
    const JsonValue& names = r.array(*cor, "parameters", "correlation");
    for (std::size_t i = 0; i < names.items.size(); ++i) {
      c.correlation_parameters.push_back(r.typed(names.items[i], Type::string, Reader::index("correlation.parameters", i)).text);
    }
    const JsonValue& m = r.array(*cor, "matrix", "correlation");
    for (std::size_t i = 0; i < m.items.size(); ++i) {
      const std::string at = Reader::index("correlation.matrix", i);
      const JsonValue& row = r.typed(m.items[i], Type::array, at);
      if (row.items.size() != names.items.size()) {
        r.fail(row, at, "expected " + std::to_string(names.items.size()) + " entries, one per correlation parameter");
      }
      std::vector<double> v;
      for (std::size_t j = 0; j < row.items.size(); ++j) v.push_back(r.number(row.items[j], Reader::index(at, j)));
      c.correlation.push_back(std::move(v));
    }
    if (!c.correlation.empty() && c.correlation.size() != names.items.size()) {
      r.fail(m, "correlation.matrix", "expected " + std::to_string(names.items.size()) + " rows");
    }
    if (cor->find("note")) c.correlation_note = r.text(*cor, "note", "correlation");
  }

  const JsonValue& targets = r.array(doc, "targets", "");
  for (std::size_t i = 0; i < targets.items.size(); ++i) {
    const std::string at = Reader::index("targets", i);
    const JsonValue& o = r.typed(targets.items[i], Type::object, at);
    CampaignTarget t;
    t.name = r.text(o, "name", at);
    t.units = r.text(o, "units", at);
    t.weight = r.number(o, "weight", at);
    t.measured = r.number(o, "measured", at);
    t.achieved = r.number(o, "achieved", at);
    t.residual = r.number(o, "residual", at);
    t.standard_error = r.number(o, "standard_error", at);
    c.targets.push_back(std::move(t));
  }
  c.objective = r.number(doc, "objective", "");
  c.best_evaluation = r.integer(doc, "best_evaluation", "");

  if (const JsonValue* sc = doc.find("screening")) {
    r.typed(*sc, Type::object, "screening");
    c.screening_ran = r.boolean(*sc, "ran", "screening");
    c.screening_design = r.text(*sc, "design", "screening");
    const JsonValue& resp = r.array(*sc, "responses", "screening");
    for (std::size_t i = 0; i < resp.items.size(); ++i) {
      const std::string at = Reader::index("screening.responses", i);
      const JsonValue& o = r.typed(resp.items[i], Type::object, at);
      ScreeningResponseView s;
      s.response = r.text(o, "response", at);
      s.lenth_margin = r.number(o, "lenth_margin", at);
      s.substituted_runs = r.integer(o, "substituted_runs", at);
      const JsonValue& me = r.object(o, "main_effects", at);
      for (const auto& [k, v] : me.members) s.main_effects.emplace_back(k, r.number(v, at + ".main_effects." + k));
      c.screening.push_back(std::move(s));
    }
  }

  if (const JsonValue* fi = doc.find("fitting")) {
    const std::string F = "fitting";
    r.typed(*fi, Type::object, F);
    c.has_fitting = true;
    c.direct_search = r.boolean(*fi, "direct_search", F);
    c.fitting_note = r.text(*fi, "note", F);
    const JsonValue& act = r.array(*fi, "active", F);
    for (std::size_t i = 0; i < act.items.size(); ++i) {
      const JsonValue& a = r.typed(act.items[i], Type::string, Reader::index("fitting.active", i));
      if (!c.parameter(a.text)) r.fail(a, Reader::index("fitting.active", i), "\"" + a.text + "\" is not one of the parameters");
      c.active.push_back(a.text);
    }
    const JsonValue& rounds = r.array(*fi, "rounds", F);
    for (std::size_t i = 0; i < rounds.items.size(); ++i) {
      const std::string at = Reader::index("fitting.rounds", i);
      const JsonValue& o = r.typed(rounds.items[i], Type::object, at);
      FittingRoundView fr;
      fr.iteration = r.integer(o, "iteration", at);
      fr.method = r.text(o, "method", at);
      fr.radius = r.number(o, "radius", at);
      fr.predicted = r.number(o, "predicted", at);
      fr.achieved = r.number(o, "achieved", at);
      fr.evaluation = r.integer(o, "evaluation", at);
      fr.improved = r.boolean(o, "improved", at);
      c.rounds.push_back(std::move(fr));
    }
    const JsonValue& sur = r.array(*fi, "surrogates", F);
    for (std::size_t i = 0; i < sur.items.size(); ++i) {
      const std::string at = Reader::index("fitting.surrogates", i);
      const JsonValue& o = r.typed(sur.items[i], Type::object, at);
      SurrogateView s;
      s.target = r.text(o, "target", at);
      s.r2 = r.number(o, "r2", at);
      s.r2_pred = r.number(o, "r2_pred", at);
      s.points = r.integer(o, "points", at);
      const JsonValue& terms = r.array(o, "terms", at);
      for (std::size_t k = 0; k < terms.items.size(); ++k) {
        const std::string tat = Reader::index(at + ".terms", k);
        const JsonValue& to = r.typed(terms.items[k], Type::object, tat);
        SurrogateTermView t;
        t.label = r.text(to, "term", tat);
        t.powers = term_powers(t.label, c.active.size(), r, *to.find("term"), tat + ".term");
        t.coef = r.number(to, "coef", tat);
        s.terms.push_back(std::move(t));
      }
      c.surrogates.push_back(std::move(s));
    }
  }

  if (const JsonValue* re = doc.find("refinement")) {
    const std::string R = "refinement";
    r.typed(*re, Type::object, R);
    c.refinement_ran = r.boolean(*re, "ran", R);
    c.refinement_summary = r.text(*re, "summary", R);
    c.refinement_start = r.number(*re, "start_objective", R);
    c.refinement_end = r.number(*re, "end_objective", R);
    c.covariance = r.boolean(*re, "covariance", R);
    if (const JsonValue* jb = re->find("jacobian")) {
      const std::string J = R + ".jacobian";
      r.typed(*jb, Type::object, J);
      c.jacobian_method = r.text(*jb, "method", J);
      c.jacobian_points = r.integer(*jb, "points", J);
      c.jacobian_radius = r.number(*jb, "radius_coded", J);
      c.jacobian_scatter = r.number(*jb, "scatter_standard_errors", J);
    }
  }

  if (const JsonValue* va = doc.find("validation")) {
    const std::string V = "validation";
    r.typed(*va, Type::object, V);
    c.validation_ran = r.boolean(*va, "ran", V);
    c.validation_tests = r.integer(*va, "tests_per_candidate", V);
    const JsonValue& cands = r.array(*va, "candidates", V);
    for (std::size_t i = 0; i < cands.items.size(); ++i) {
      const std::string at = Reader::index("validation.candidates", i);
      const JsonValue& o = r.typed(cands.items[i], Type::object, at);
      CampaignView::ValidationCandidateView v;
      v.evaluation = r.integer(o, "evaluation", at);
      v.stage = r.text(o, "stage", at);
      v.plan_objective = r.number(o, "plan_objective", at);
      v.validation_objective = r.number(o, "validation_objective", at);
      v.pooled_objective = r.number(o, "pooled_objective", at);
      v.chosen = r.boolean(o, "chosen", at);
      if (o.find("model")) v.model = r.integer(o, "model", at);
      c.validation.push_back(std::move(v));
    }
    if (va->find("models")) {
      const JsonValue& ms = r.array(*va, "models", V);
      for (std::size_t i = 0; i < ms.items.size(); ++i) {
        const std::string at = Reader::index("validation.models", i);
        const JsonValue& o = r.typed(ms.items[i], Type::object, at);
        CampaignView::ModelView m;
        const JsonValue& names = r.array(o, "active", at);
        for (std::size_t j = 0; j < names.items.size(); ++j)
          m.active.push_back(r.typed(names.items[j], Type::string, Reader::index(at + ".active", j)).text);
        m.bootstrap_fraction = r.number(o, "bootstrap_fraction", at);
        m.best_pooled_objective = r.number(o, "best_pooled_objective", at);
        m.chosen = r.boolean(o, "chosen", at);
        c.models.push_back(std::move(m));
      }
    }
    if (const JsonValue* su = va->find("surface")) {
      const std::string S = "validation.surface";
      r.typed(*su, Type::object, S);
      c.surface_present = true;
      c.surface_computed = r.boolean(*su, "computed", S);
      c.surface_used = r.boolean(*su, "used", S);
      c.surface_reason = r.text(*su, "reason", S);
      c.surface_points = r.integer(*su, "points", S);
      c.surface_predicted = r.number(*su, "predicted_objective", S);
      c.surface_pooled = r.number(*su, "pooled_objective", S);
      c.surface_candidate = r.integer(*su, "candidate_evaluation", S);
      c.surface_candidate_pooled = r.number(*su, "candidate_pooled_objective", S);
    }
    if (doc.find("tests_behind_targets")) c.tests_behind_targets = r.integer(doc, "tests_behind_targets", "");
  }

  const JsonValue& hist = r.array(doc, "history", "");
  for (std::size_t i = 0; i < hist.items.size(); ++i) {
    const std::string at = Reader::index("history", i);
    const JsonValue& o = r.typed(hist.items[i], Type::object, at);
    HistoryEntry h;
    h.evaluation = r.integer(o, "evaluation", at);
    h.stage = r.text(o, "stage", at);
    h.objective = r.number(o, "objective", at);
    c.history.push_back(std::move(h));
  }
  read_history_csv(folder / "history.csv", c);
  return c;
}

}  // namespace bpmcal::reports
