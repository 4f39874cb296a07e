#include "calibration/library/material_record.hpp"

#include <charconv>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "calibration/util/path_check.hpp"
#include "calibration/util/toml_number.hpp"
#include "calibration/util/input_error.hpp"
#include "calibration/util/sha256.hpp"
#include "calibration/util/toml_keys.hpp"
#include "calibration/util/toml_string.hpp"
#include "calibration/protocols/cluster_source.hpp"

namespace bpmcal::calib {

namespace {

constexpr const char* kChecksumPrefix = "checksum = \"sha256:";

// A TOML string: a multi-line literal string for readable multi-line text (a spec file), else a
// basic string (JSON's escapes are TOML's).
std::string toml_string(const std::string& s) {
  bool literal_ok = s.find('\n') != std::string::npos && s.find("'''") == std::string::npos && s.back() != '\'';
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != '\n' && c != '\t') || u == 0x7f || c == '\r') literal_ok = false;
  }
  if (literal_ok) return "'''\n" + s + "'''";
  return toml_basic_string(s);
}

std::string key_text(const std::string& k) { return toml_basic_string(k); }

std::string seed_text(std::uint64_t v) {
  // TOML integers are signed 64-bit: larger seeds are written as strings.
  if (v <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) return std::to_string(v);
  return "\"" + std::to_string(v) + "\"";
}

// Splits a record's text into its checksum (empty when there is no checksum line) and the bytes
// it covers (the text without that line).
std::pair<std::string, std::string> split_checksum(const std::string& text) {
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    const std::size_t next = eol == std::string::npos ? text.size() : eol + 1;
    if (text.compare(pos, std::char_traits<char>::length(kChecksumPrefix), kChecksumPrefix) == 0) {
      const std::size_t start = pos + std::char_traits<char>::length(kChecksumPrefix);
      const std::size_t end = text.find('"', start);
      std::string sum = end != std::string::npos && end < next ? text.substr(start, end - start) : std::string("?");
      return {sum, text.substr(0, pos) + text.substr(next)};
    }
    pos = next;
  }
  return {"", text};
}

// Reading helpers with file/line/key errors.
struct In {
  std::string file;

  long line(const toml::node* n) const { return n ? static_cast<long>(n->source().begin.line) : 0; }
  [[noreturn]] void fail(const toml::node* n, const std::string& key, const std::string& what) const {
    throw InputError(file, line(n), key, what);
  }
  const toml::table* table(const toml::table& parent, const char* key, const std::string& where) const {
    const toml::node* n = parent.get(key);
    if (!n) return nullptr;
    if (!n->is_table()) fail(n, where + key, "expected a table");
    return n->as_table();
  }
  const toml::array* array(const toml::table& parent, const char* key, const std::string& where) const {
    const toml::node* n = parent.get(key);
    if (!n) return nullptr;
    if (!n->is_array()) fail(n, where + key, "expected an array");
    return n->as_array();
  }
  void text(const toml::table& t, const char* key, const std::string& where, std::string& out,
            bool required = false) const {
    const toml::node* n = t.get(key);
    if (!n) {
      if (required) fail(&t, where + key, "missing (a string is required)");
      return;
    }
    if (!n->is_string()) fail(n, where + key, "expected a string");
    out = n->value<std::string>().value();
  }
  double number_of(const toml::node& n, const std::string& key) const {
    if (!n.is_number()) fail(&n, key, "expected a number");
    return io::toml_number(n);
  }
  void number(const toml::table& t, const char* key, const std::string& where, double& out,
              bool required = false) const {
    const toml::node* n = t.get(key);
    if (!n) {
      if (required) fail(&t, where + key, "missing (a number is required)");
      return;
    }
    out = number_of(*n, where + key);
  }
  void integer(const toml::table& t, const char* key, const std::string& where, long long& out) const {
    const toml::node* n = t.get(key);
    if (!n) return;
    if (!n->is_integer()) fail(n, where + key, "expected an integer");
    out = n->value<long long>().value();
  }
  const toml::table& table_of(const toml::node& n, const std::string& key) const {
    if (!n.is_table()) fail(&n, key, "expected a table");
    return *n.as_table();
  }
  // [[x, y, z, r], ...] in `scale` metres per unit.
  ClusterTemplate spheres(const toml::array& a, const std::string& key, double scale) const {
    ClusterTemplate t;
    for (const auto& row : a) {
      if (!row.is_array() || row.as_array()->size() != 4) fail(&row, key, "expected [x, y, z, r] rows");
      const toml::array& r = *row.as_array();
      const double x = number_of(r[0], key), y = number_of(r[1], key), z = number_of(r[2], key),
                   rad = number_of(r[3], key);
      t.positions.emplace_back(scale * x, scale * y, scale * z);
      t.radii.push_back(scale * rad);
    }
    return t;
  }
};

std::string record_label(const RecordReadOptions& opt, const std::string& file) {
  const std::string n = opt.expected_name.empty() ? std::filesystem::path(file).stem().string() : opt.expected_name;
  return "record '" + n + "'";
}

void read_template_table(const In& in, const toml::table& t, const std::string& where, bool draft,
                         const std::filesystem::path& base, EmbeddedTemplate& out) {
  io::reject_unknown_keys(in.file, t, where, {"name", "source", "source_sha256", "spheres_m", "file", "envelope_volume_m3"});
  in.text(t, "name", where, out.spheres.name);
  in.text(t, "source", where, out.source);
  in.text(t, "source_sha256", where, out.source_sha256);
  const toml::node* file = t.get("file");
  const toml::array* sp = in.array(t, "spheres_m", where);
  if (file && sp) in.fail(file, where + "file", "give either file or spheres_m, not both");
  if (file) {
    if (!draft) in.fail(file, where + "file", "a library record embeds its spheres (spheres_m); file is for drafts");
    if (!file->is_string()) in.fail(file, where + "file", "expected a file name");
    const std::string name = file->value<std::string>().value();
    const std::filesystem::path path = std::filesystem::path(name).is_absolute() ? std::filesystem::path(name)
                                                                                 : base / name;
    const std::string given = out.spheres.name;
    out.spheres = read_cluster_template(path);
    if (!given.empty()) out.spheres.name = given;
    out.source = path.lexically_normal().generic_string();
    out.source_sha256 = io::sha256_file(path);
  } else if (sp) {
    const std::string given = out.spheres.name;
    out.spheres = in.spheres(*sp, where + "spheres_m", 1.0);
    out.spheres.name = given;
  } else {
    in.fail(&t, where + "spheres_m", "missing: the template's spheres ([x, y, z, r] in m)");
  }
  if (out.spheres.name.empty()) in.fail(&t, where + "name", "missing (a template name is required)");
  // The rock's volume the spheres stand for (engine/geometry/cluster_template.hpp): the record's
  // own value wins over a file's.
  if (const toml::node* ev = t.get("envelope_volume_m3")) {
    double v = 0.0;
    in.number(t, "envelope_volume_m3", where, v);
    if (!(v > 0.0) || !std::isfinite(v) || v < out.spheres.solid_volume())
      in.fail(ev, where + "envelope_volume_m3", "expected a finite volume (m^3) at least the spheres' own (" +
                                                     toml_number(out.spheres.solid_volume()) + ")");
    out.spheres.envelope_volume = v;
  }
}

// The record's [posterior] (material_record.hpp, MaterialPosterior): one canonical text.
std::string posterior_text(const MaterialPosterior& p) {
  if (p.samples <= 0) return "";
  const auto n = toml_number;
  std::string s = "\n[posterior]  # the calibration's posterior (docs/calibration.md, \"Posterior\"): 95 % intervals, units as each says\n";
  s += "samples = " + std::to_string(p.samples) + "\nmax_r_hat = " + n(p.max_r_hat) + "\n";
  for (const auto& q : p.parameters)
    s += "\n[[posterior.parameter]]\nname = " + toml_basic_string(q.name) + "\nunit = " + toml_basic_string(q.unit) +
         "\nmedian = " + n(q.median) + "\nlower95 = " + n(q.lower95) + "\nupper95 = " + n(q.upper95) +
         "\nidentified = " + (q.identified ? "true" : "false") + "\n";
  for (const auto& c : p.combinations)
    s += "\n[[posterior.combination]]  # the group's best-known product; half-widths relative (-)\nlabel = " +
         toml_basic_string(c.label) + "\ntext = " + toml_basic_string(c.text) + "\nmedian = " + n(c.median) +
         "\nlower95 = " + n(c.lower95) + "\nupper95 = " + n(c.upper95) + "\nhalf_width95 = " + n(c.half_width95) +
         "\nlab_floor_half_width95 = " + n(c.lab_floor_half_width95) + "\n";
  return s;
}

std::string validate_posterior(const MaterialPosterior& p) {
  if (p.samples < 0) return "posterior.samples: must be >= 0";
  if (p.samples == 0 && (!p.parameters.empty() || !p.combinations.empty())) return "posterior.samples: must be > 0 with intervals";
  std::set<std::string> names;
  for (const auto& q : p.parameters) {
    if (q.name.empty()) return "posterior.parameter.name: empty";
    if (!names.insert(q.name).second) return "posterior.parameter.name = '" + q.name + "': used twice";
    if (!(std::isfinite(q.lower95) && std::isfinite(q.upper95) && q.lower95 <= q.median && q.median <= q.upper95))
      return "posterior.parameter '" + q.name + "': expected finite lower95 <= median <= upper95";
  }
  for (const auto& c : p.combinations) {
    if (c.label.empty()) return "posterior.combination.label: empty";
    if (!(std::isfinite(c.lower95) && std::isfinite(c.upper95) && c.lower95 <= c.median && c.median <= c.upper95))
      return "posterior.combination '" + c.label + "': expected finite lower95 <= median <= upper95";
    if (!(c.half_width95 >= 0.0)) return "posterior.combination '" + c.label + "': half_width95 must be >= 0";
  }
  return "";
}

bool boolean_of(const In& in, const toml::table& t, const char* key, const std::string& where, bool fallback) {
  const toml::node* n = t.get(key);
  if (!n) return fallback;
  if (!n->is_boolean()) in.fail(n, where + key, "expected true or false");
  return n->value<bool>().value();
}

// A posterior median with its 95 % interval (the keys median, lower95, upper95), in order.
void read_interval(const In& in, const toml::table& t, const std::string& where, double& median, double& lower, double& upper) {
  in.number(t, "median", where, median, true);
  in.number(t, "lower95", where, lower, true);
  in.number(t, "upper95", where, upper, true);
  if (!(lower <= median && median <= upper))
    in.fail(&t, where + "median", "expected lower95 <= median <= upper95 (" + toml_number(lower) + ", " + toml_number(median) + ", " +
                                      toml_number(upper) + ")");
}

// [posterior] with its [[posterior.parameter]] and [[posterior.combination]] tables.
void read_posterior(const In& in, const toml::table& root, MaterialPosterior& out) {
  const toml::table* p = in.table(root, "posterior", "");
  if (!p) return;
  const std::string w = "posterior.";
  io::reject_unknown_keys(in.file, *p, w, {"samples", "max_r_hat", "parameter", "combination"});
  long long samples = 0;
  in.integer(*p, "samples", w, samples);
  if (samples < 1 || samples > 2000000000LL) in.fail(p->get("samples") ? p->get("samples") : p, w + "samples", "expected a positive whole number of draws");
  out.samples = static_cast<int>(samples);
  in.number(*p, "max_r_hat", w, out.max_r_hat);
  if (const toml::array* a = in.array(*p, "parameter", w)) {
    for (const auto& e : *a) {
      const std::string k = w + "parameter.";
      const toml::table& t = in.table_of(e, w + "parameter");
      io::reject_unknown_keys(in.file, t, k, {"name", "unit", "median", "lower95", "upper95", "identified"});
      MaterialInterval q;
      in.text(t, "name", k, q.name, true);
      in.text(t, "unit", k, q.unit);
      read_interval(in, t, k, q.median, q.lower95, q.upper95);
      q.identified = boolean_of(in, t, "identified", k, true);
      out.parameters.push_back(q);
    }
  }
  if (const toml::array* a = in.array(*p, "combination", w)) {
    for (const auto& e : *a) {
      const std::string k = w + "combination.";
      const toml::table& t = in.table_of(e, w + "combination");
      io::reject_unknown_keys(in.file, t, k, {"label", "text", "median", "lower95", "upper95", "half_width95", "lab_floor_half_width95"});
      MaterialCombination c;
      in.text(t, "label", k, c.label, true);
      in.text(t, "text", k, c.text);
      read_interval(in, t, k, c.median, c.lower95, c.upper95);
      in.number(t, "half_width95", k, c.half_width95, true);
      in.number(t, "lab_floor_half_width95", k, c.lab_floor_half_width95);
      if (!(c.half_width95 >= 0.0)) in.fail(t.get("half_width95"), k + "half_width95", "expected a half-width >= 0");
      out.combinations.push_back(c);
    }
  }
}

// Schema 1.
CalibratedMaterial parse_v1(const toml::table& root, const In& in, bool draft, const std::filesystem::path& base) {
  io::reject_unknown_keys(in.file, root, "",
                          {"checksum", "schema_version", "name", "status", "description", "rock_description", "bond",
                           "rock", "steel", "rock_rock", "rock_steel", "test", "batch", "validity", "packing",
                           "provenance", "size_distribution", "parameter", "correlation", "target", "posterior",
                           "template"});
  CalibratedMaterial m;
  in.text(root, "name", "", m.name, true);
  in.text(root, "status", "", m.status);
  in.text(root, "description", "", m.description);
  in.text(root, "rock_description", "", m.rock_description);

  SpbConfig cfg;
  read_spb_tables(root, in.file, cfg);
  if (!cfg.cluster_files.empty())
    in.fail(root.get("batch"), "batch.clusters", "a material record embeds its templates ([[template]]), not file names");
  m.material = cfg.material;
  m.options = cfg.options;
  m.plan = cfg.plan;

  if (const toml::table* v = in.table(root, "validity", "")) {
    io::reject_unknown_keys(in.file, *v, "validity.",
                            {"height_min_m", "height_max_m", "plate_speed_min_m_s", "plate_speed_max_m_s"});
    in.number(*v, "height_min_m", "validity.", m.validity.height_min_m);
    in.number(*v, "height_max_m", "validity.", m.validity.height_max_m);
    in.number(*v, "plate_speed_min_m_s", "validity.", m.validity.plate_speed_min_m_s);
    in.number(*v, "plate_speed_max_m_s", "validity.", m.validity.plate_speed_max_m_s);
  }
  if (const toml::table* p = in.table(root, "packing", "")) {
    for (auto&& [k, v] : *p) {
      if (!v.is_string()) in.fail(&v, "packing." + std::string(k.str()), "expected a string (free text)");
      m.packing.emplace_back(std::string(k.str()), v.value<std::string>().value());
    }
  }
  if (const toml::table* p = in.table(root, "provenance", "")) {
    const std::string w = "provenance.";
    io::reject_unknown_keys(in.file, *p, w,
                            {"dataset_name", "dataset_path", "dataset_sha256", "calibration_spec", "design_summary",
                             "objective_history", "bpmcal_version", "date", "seeds"});
    MaterialProvenance& pr = m.provenance;
    in.text(*p, "dataset_name", w, pr.dataset_name);
    in.text(*p, "dataset_path", w, pr.dataset_path);
    in.text(*p, "dataset_sha256", w, pr.dataset_sha256);
    in.text(*p, "calibration_spec", w, pr.calibration_spec);
    in.text(*p, "design_summary", w, pr.design_summary);
    in.text(*p, "bpmcal_version", w, pr.bpmcal_version);
    in.text(*p, "date", w, pr.date);
    if (const toml::table* s = in.table(*p, "seeds", w)) {
      for (auto&& [k, v] : *s) {
        const std::string key = w + "seeds." + std::string(k.str());
        std::uint64_t seed = 0;
        if (v.is_integer()) {
          const long long x = v.value<long long>().value();
          if (x < 0) in.fail(&v, key, "expected a non-negative seed");
          seed = static_cast<std::uint64_t>(x);
        } else if (v.is_string()) {
          const std::string t = v.value<std::string>().value();
          const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), seed);
          if (t.empty() || ec != std::errc() || end != t.data() + t.size()) in.fail(&v, key, "expected a seed (integer)");
        } else {
          in.fail(&v, key, "expected a seed (integer)");
        }
        pr.seeds.emplace_back(std::string(k.str()), seed);
      }
    }
    if (const toml::array* h = in.array(*p, "objective_history", w)) {
      for (const auto& e : *h) {
        const std::string key = w + "objective_history";
        const toml::table& row = in.table_of(e, key);
        io::reject_unknown_keys(in.file, row, key + ".", {"evaluation", "stage", "objective"});
        MaterialObjectiveRow r;
        long long ev = 0;
        in.integer(row, "evaluation", key + ".", ev);
        r.evaluation = static_cast<int>(ev);
        in.text(row, "stage", key + ".", r.stage);
        in.number(row, "objective", key + ".", r.objective, true);
        pr.objective_history.push_back(r);
      }
    }
  }
  if (const toml::array* a = in.array(root, "size_distribution", "")) {
    for (const auto& e : *a) {
      const toml::table& t = in.table_of(e, "size_distribution");
      io::reject_unknown_keys(in.file, t, "size_distribution.", {"radius_m", "mass_fraction"});
      MaterialSizeClass c;
      in.number(t, "radius_m", "size_distribution.", c.radius_m, true);
      in.number(t, "mass_fraction", "size_distribution.", c.mass_fraction, true);
      m.size_distribution.push_back(c);
    }
  }
  if (const toml::array* a = in.array(root, "parameter", "")) {
    for (const auto& e : *a) {
      const toml::table& t = in.table_of(e, "parameter");
      io::reject_unknown_keys(in.file, t, "parameter.", {"name", "unit", "value", "standard_error"});
      CalibratedParameter c;
      in.text(t, "name", "parameter.", c.name, true);
      in.text(t, "unit", "parameter.", c.unit);
      in.number(t, "value", "parameter.", c.value, true);
      in.number(t, "standard_error", "parameter.", c.standard_error);
      m.parameters.push_back(c);
    }
  }
  if (const toml::table* c = in.table(root, "correlation", "")) {
    io::reject_unknown_keys(in.file, *c, "correlation.", {"parameters", "matrix"});
    if (const toml::array* names = in.array(*c, "parameters", "correlation.")) {
      std::size_t k = 0;
      for (const auto& e : *names) {
        if (!e.is_string() || k >= m.parameters.size() || e.value<std::string>().value() != m.parameters[k].name)
          in.fail(&e, "correlation.parameters", "expected the [[parameter]] names in their order");
        ++k;
      }
      if (k != m.parameters.size()) in.fail(names, "correlation.parameters", "expected every [[parameter]] name");
    }
    if (const toml::array* mat = in.array(*c, "matrix", "correlation.")) {
      for (const auto& row : *mat) {
        if (!row.is_array()) in.fail(&row, "correlation.matrix", "expected rows of numbers");
        std::vector<double> r;
        for (const auto& x : *row.as_array()) r.push_back(in.number_of(x, "correlation.matrix"));
        m.correlation.push_back(std::move(r));
      }
    }
  }
  if (const toml::array* a = in.array(root, "target", "")) {
    for (const auto& e : *a) {
      const toml::table& t = in.table_of(e, "target");
      io::reject_unknown_keys(in.file, t, "target.", {"name", "unit", "measured", "achieved"});
      MaterialTarget r;
      in.text(t, "name", "target.", r.name, true);
      in.text(t, "unit", "target.", r.unit);
      in.number(t, "measured", "target.", r.measured, true);
      in.number(t, "achieved", "target.", r.achieved, true);
      m.targets.push_back(r);
    }
  }
  read_posterior(in, root, m.posterior);
  if (const toml::array* a = in.array(root, "template", "")) {
    for (const auto& e : *a) {
      EmbeddedTemplate t;
      read_template_table(in, in.table_of(e, "template"), "template.", draft, base, t);
      m.templates.push_back(std::move(t));
    }
  }
  return m;
}

// Schema 0, the pre-release layout: flat [parameters] in lab units (GN/m3, MPa, mm), the rock
// description under `rock`, [[cluster]] templates with spheres in mm, no checksum. Everything it
// does not name keeps the thesis Table 6 / protocol defaults.
CalibratedMaterial parse_v0(const toml::table& root, const In& in) {
  io::reject_unknown_keys(in.file, root, "", {"schema_version", "name", "description", "rock", "parameters", "cluster"});
  CalibratedMaterial m;
  in.text(root, "name", "", m.name, true);
  in.text(root, "description", "", m.description);
  in.text(root, "rock", "", m.rock_description);
  m.status = "migrated from schema 0";
  if (const toml::table* p = in.table(root, "parameters", "")) {
    const std::string w = "parameters.";
    io::reject_unknown_keys(in.file, *p, w,
                            {"kn_GN_per_m3", "ks_GN_per_m3", "sigma_c_MPa", "tau_c_MPa", "bond_radius_mm",
                             "contact_radius_factor", "density_kg_per_m3", "plate_speed_m_per_s"});
    // Lab units of schema 0 -> SI.
    auto scaled = [&](const char* key, double factor, double& out) {
      double v = 0.0;
      if (!p->get(key)) return false;
      in.number(*p, key, w, v);
      out = factor * v;
      return true;
    };
    scaled("kn_GN_per_m3", 1e9, m.material.bond.kn);
    scaled("ks_GN_per_m3", 1e9, m.material.bond.ks);
    double strength = 0.0;
    if (scaled("sigma_c_MPa", 1e6, strength))
      m.material.formation.sigma_c = engine::StrengthDistribution::constant_value(strength);
    if (scaled("tau_c_MPa", 1e6, strength))
      m.material.formation.tau_c = engine::StrengthDistribution::constant_value(strength);
    double v = 0.0;
    if (p->get("bond_radius_mm")) {
      in.number(*p, "bond_radius_mm", w, v);
      m.material.formation.radius_mode = engine::BondFormationParams::RadiusMode::absolute;
      m.material.formation.radius_absolute = 1e-3 * v;
    }
    in.number(*p, "contact_radius_factor", w, m.material.formation.contact_factor);
    // Checked here, with its line: a density <= 0 would otherwise surface as an unstable run.
    in.number(*p, "density_kg_per_m3", w, m.material.rock.density);
    if (!(m.material.rock.density > 0.0) || !std::isfinite(m.material.rock.density))
      in.fail(p->get("density_kg_per_m3"), w + "density_kg_per_m3", "expected a positive density (kg/m3)");
    in.number(*p, "plate_speed_m_per_s", w, m.options.press.speed);
  }
  if (const toml::array* a = in.array(root, "cluster", "")) {
    for (const auto& e : *a) {
      const toml::table& t = in.table_of(e, "cluster");
      io::reject_unknown_keys(in.file, t, "cluster.", {"name", "spheres_mm"});
      EmbeddedTemplate et;
      const toml::array* sp = in.array(t, "spheres_mm", "cluster.");
      if (!sp) in.fail(&t, "cluster.spheres_mm", "missing: the cluster's spheres ([x, y, z, r] in mm)");
      et.spheres = in.spheres(*sp, "cluster.spheres_mm", 1e-3);
      in.text(t, "name", "cluster.", et.spheres.name, true);
      m.templates.push_back(std::move(et));
    }
  }
  return m;
}

}  // namespace

bool valid_material_name(const std::string& name) {
  if (name.empty() || name.size() > 100) return false;
  auto ok = [](char c, bool first) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           (!first && (c == '.' || c == '_' || c == '-'));
  };
  for (std::size_t k = 0; k < name.size(); ++k)
    if (!ok(name[k], k == 0)) return false;
  return true;
}

std::vector<RecordNumber> record_numbers(const SpbMaterial& m, const SpbOptions& o) {
  std::vector<RecordNumber> v;
  v.push_back({"bond.kn", m.bond.kn, "N/m3"});
  v.push_back({"bond.ks", m.bond.ks, "N/m3"});
  v.push_back({"bond.damping_ratio", m.bond.damping_ratio, "-"});
  if (m.formation.radius_mode == engine::BondFormationParams::RadiusMode::absolute)
    v.push_back({"bond.radius", m.formation.radius_absolute, "m"});
  else
    v.push_back({"bond.radius_multiplier", m.formation.radius_multiplier, "-"});
  v.push_back({"bond.contact_radius_factor", m.formation.contact_factor, "-"});
  auto strength = [&](const std::string& key, const engine::StrengthDistribution& d) {
    using K = engine::StrengthDistribution::Kind;
    switch (d.kind) {
      case K::constant: v.push_back({key, d.value, "Pa"}); break;
      case K::uniform:
        v.push_back({key + ".low", d.low, "Pa"});
        v.push_back({key + ".high", d.high, "Pa"});
        break;
      case K::truncated_normal:
        v.push_back({key + ".mean", d.mean, "Pa"});
        v.push_back({key + ".sd", d.sd, "Pa"});
        v.push_back({key + ".low", d.low, "Pa"});
        v.push_back({key + ".high", d.high, "Pa"});
        break;
      case K::weibull:
        v.push_back({key + ".modulus", d.modulus, "-"});
        v.push_back({key + ".scale", d.scale, "Pa"});
        break;
    }
  };
  strength("bond.sigma_c", m.formation.sigma_c);
  strength("bond.tau_c", m.formation.tau_c);
  for (const auto& [key, mat] : {std::pair<std::string, const engine::Material*>{"rock", &m.rock}, {"steel", &m.steel}}) {
    v.push_back({key + ".density", mat->density, "kg/m3"});
    v.push_back({key + ".shear_modulus", mat->shear_modulus, "Pa"});
    v.push_back({key + ".poisson", mat->poisson, "-"});
  }
  for (const auto& [key, in] :
       {std::pair<std::string, const engine::Interaction*>{"rock_rock", &m.rock_rock}, {"rock_steel", &m.rock_steel}}) {
    v.push_back({key + ".friction", in->friction, "-"});
    v.push_back({key + ".restitution", in->restitution, "-"});
    v.push_back({key + ".rolling_friction", in->rolling_friction, "-"});
  }
  v.push_back({"test.speed", o.press.speed, "m/s"});
  v.push_back({"test.stroke_fraction", o.press.stroke_fraction, "-"});
  v.push_back({"test.contact_threshold_N", o.press.contact_threshold_N, "N"});
  v.push_back({"test.compression_limit", o.press.compression_limit, "-"});
  v.push_back({"test.stop_force_fraction", o.press.stop_force_fraction, "-"});
  v.push_back({"test.extra_stroke", o.press.extra_stroke, "-"});
  v.push_back({"test.dt_fraction", o.dt_fraction, "-"});
  v.push_back({"test.mass_scale", o.mass_scale, "-"});
  v.push_back({"test.local_damping", o.local_damping, "-"});
  v.push_back({"test.overlap_tolerance", o.overlap_tolerance, "-"});
  v.push_back({"test.skin_fraction", o.skin_fraction, "-"});
  v.push_back({"test.split_fraction", o.split_fraction, "-"});
  return v;
}

bool material_value(const CalibratedMaterial& m, const std::string& key, double& out) {
  for (const auto& r : record_numbers(m.material, m.options))
    if (r.key == key) {
      out = r.value;
      return true;
    }
  return false;
}

std::string template_text(const ClusterTemplate& t) {
  std::string s;
  for (std::size_t k = 0; k < t.size(); ++k)
    s += toml_number(t.positions[k].x()) + ' ' + toml_number(t.positions[k].y()) + ' ' + toml_number(t.positions[k].z()) + ' ' +
         toml_number(t.radii[k]) + '\n';
  return s;
}

SpbMaterial spb_material_of(const CalibratedMaterial& m) { return m.material; }

SpbConfig spb_config_of(const CalibratedMaterial& m) {
  SpbConfig cfg;
  cfg.material = m.material;
  cfg.options = m.options;
  cfg.plan = m.plan;
  cfg.plan.templates.clear();
  for (const auto& t : m.templates) cfg.plan.templates.push_back(t.spheres);
  return cfg;
}

CalibratedMaterial material_from_config(const std::string& name, const SpbConfig& cfg) {
  CalibratedMaterial m;
  m.name = name;
  m.material = cfg.material;
  m.options = cfg.options;
  m.plan = cfg.plan;
  m.plan.templates.clear();
  std::vector<ClusterTemplate> templates = cfg.plan.templates;
  if (templates.empty())
    for (const auto& f : cfg.cluster_files) templates.push_back(read_cluster_template(f));
  for (std::size_t k = 0; k < templates.size(); ++k) {
    EmbeddedTemplate t;
    t.spheres = templates[k];
    if (std::string why; k < cfg.cluster_files.size() && io::path_is(cfg.cluster_files[k], io::PathKind::file, why)) {
      t.source = cfg.cluster_files[k];
      t.source_sha256 = io::sha256_file(cfg.cluster_files[k]);
    }
    m.templates.push_back(std::move(t));
  }
  if (!cfg.plan.heights_m.empty()) {
    m.validity.height_min_m = *std::min_element(cfg.plan.heights_m.begin(), cfg.plan.heights_m.end());
    m.validity.height_max_m = *std::max_element(cfg.plan.heights_m.begin(), cfg.plan.heights_m.end());
  }
  m.validity.plate_speed_min_m_s = m.validity.plate_speed_max_m_s = cfg.options.press.speed;
  m.provenance.bpmcal_version = BPMCAL_VERSION;
  return m;
}

std::string validate(const CalibratedMaterial& m) {
  std::ostringstream os;
  if (!valid_material_name(m.name)) return "name = '" + m.name + "': expected letters, digits, '.', '_' or '-' (not first)";
  if (m.schema_version != kMaterialSchemaVersion)
    return "schema_version = " + std::to_string(m.schema_version) + ": expected " + std::to_string(kMaterialSchemaVersion);
  if (m.templates.empty()) return "template: at least one cluster template is needed";
  std::set<std::string> names;
  for (const auto& t : m.templates) {
    if (t.spheres.name.empty()) return "template.name: empty";
    if (!names.insert(t.spheres.name).second) return "template.name = '" + t.spheres.name + "': used twice";
    if (t.spheres.positions.size() != t.spheres.radii.size() || t.spheres.size() < 2)
      return "template '" + t.spheres.name + "': at least 2 spheres are needed";
  }
  try {
    validate_spb_config(spb_config_of(m), "");
  } catch (const InputError& e) {
    return e.what();
  }
  names.clear();
  for (const auto& p : m.parameters) {
    if (p.name.empty()) return "parameter.name: empty";
    if (!names.insert(p.name).second) return "parameter.name = '" + p.name + "': used twice";
    if (!std::isfinite(p.value)) return "parameter '" + p.name + "': value must be finite";
    if (p.standard_error < 0.0) return "parameter '" + p.name + "': standard_error must be >= 0 (or nan: unknown)";
    double rec = 0.0;
    if (material_value(m, p.name, rec) && std::abs(rec - p.value) > 1e-12 * std::abs(rec))
      return "parameter '" + p.name + "' = " + toml_number(p.value) + " disagrees with the record's " + p.name + " = " +
             toml_number(rec);
  }
  if (!m.correlation.empty()) {
    const std::size_t n = m.parameters.size();
    if (m.correlation.size() != n) return "correlation.matrix: expected " + std::to_string(n) + " rows, one per parameter";
    for (std::size_t i = 0; i < n; ++i) {
      if (m.correlation[i].size() != n) return "correlation.matrix: row " + std::to_string(i + 1) + " needs " + std::to_string(n) + " entries";
      for (std::size_t j = 0; j < n; ++j) {
        const double r = m.correlation[i][j];
        if (i == j && std::abs(r - 1.0) > 1e-12) return "correlation.matrix: the diagonal must be 1";
        if (!(std::abs(r) <= 1.0 + 1e-12)) return "correlation.matrix: entries must lie in [-1, 1]";
        if (j < i && std::abs(r - m.correlation[j][i]) > 1e-12) return "correlation.matrix: must be symmetric";
      }
    }
  }
  double sum = 0.0;
  for (const auto& c : m.size_distribution) {
    if (!(c.radius_m > 0.0)) return "size_distribution.radius_m: must be positive (m)";
    if (!(c.mass_fraction >= 0.0 && c.mass_fraction <= 1.0)) return "size_distribution.mass_fraction: must lie in [0, 1]";
    sum += c.mass_fraction;
  }
  if (!m.size_distribution.empty() && std::abs(sum - 1.0) > 1e-6) return "size_distribution: mass fractions must sum to 1";
  const MaterialValidity& v = m.validity;
  if (v.height_min_m < 0 || v.height_max_m < v.height_min_m)
    return "validity: expected 0 <= height_min_m <= height_max_m (m)";
  if (v.plate_speed_min_m_s < 0 || v.plate_speed_max_m_s < v.plate_speed_min_m_s)
    return "validity: expected 0 <= plate_speed_min_m_s <= plate_speed_max_m_s (m/s)";
  for (const auto& r : m.provenance.objective_history)
    if (r.evaluation < 1) return "provenance.objective_history: evaluation numbers start at 1";
  if (const std::string p = validate_posterior(m.posterior); !p.empty()) return p;
  return os.str();
}

std::string material_record_text(const CalibratedMaterial& m) {
  const auto n = toml_number;
  std::string s;
  s += "# bpmcal calibrated material record, schema " + std::to_string(kMaterialSchemaVersion) +
       " (calibration/library/material_record.hpp; data/materials/README.md).\n";
  s += "# SI units. The checksum covers every byte of this file but its own line: edit a copy without\n";
  s += "# the checksum line (a draft) and `bpmcal library add DRAFT --force`.\n";
  s += "schema_version = " + std::to_string(kMaterialSchemaVersion) + "\n";
  s += "name = " + toml_basic_string(m.name) + "\n";
  s += "status = " + toml_string(m.status) + "\n";
  s += "description = " + toml_string(m.description) + "\n";
  s += "rock_description = " + toml_string(m.rock_description) + "\n\n";
  SpbConfig cfg = spb_config_of(m);
  cfg.cluster_files.clear();
  s += spb_tables_toml(cfg);

  const MaterialValidity& v = m.validity;
  s += "\n[validity]  # what it was calibrated for (0: not stated)\n";
  s += "height_min_m = " + n(v.height_min_m) + "\nheight_max_m = " + n(v.height_max_m) + "\n";
  s += "plate_speed_min_m_s = " + n(v.plate_speed_min_m_s) + "\nplate_speed_max_m_s = " + n(v.plate_speed_max_m_s) + "\n";

  if (!m.packing.empty()) {
    s += "\n[packing]  # free text\n";
    auto sorted = m.packing;  // a TOML table has no order: the canonical one is by key
    std::sort(sorted.begin(), sorted.end());
    for (const auto& [k, val] : sorted) s += key_text(k) + " = " + toml_string(val) + "\n";
  }

  const MaterialProvenance& p = m.provenance;
  s += "\n[provenance]\n";
  s += "dataset_name = " + toml_string(p.dataset_name) + "\n";
  s += "dataset_path = " + toml_string(p.dataset_path) + "\n";
  s += "dataset_sha256 = " + toml_string(p.dataset_sha256) + "\n";
  s += "design_summary = " + toml_string(p.design_summary) + "\n";
  s += "bpmcal_version = " + toml_string(p.bpmcal_version) + "\n";
  s += "date = " + toml_string(p.date) + "\n";
  s += "seeds = {";
  for (std::size_t k = 0; k < p.seeds.size(); ++k)
    s += (k ? ", " : " ") + key_text(p.seeds[k].first) + " = " + seed_text(p.seeds[k].second);
  s += p.seeds.empty() ? "}\n" : " }\n";
  s += "objective_history = [";
  for (const auto& r : p.objective_history)
    s += "\n  { evaluation = " + std::to_string(r.evaluation) + ", stage = " + toml_basic_string(r.stage) +
         ", objective = " + n(r.objective) + " },";
  s += p.objective_history.empty() ? "]\n" : "\n]\n";
  s += "calibration_spec = " + toml_string(p.calibration_spec) + "\n";

  for (const auto& c : m.size_distribution)
    s += "\n[[size_distribution]]\nradius_m = " + n(c.radius_m) + "\nmass_fraction = " + n(c.mass_fraction) + "\n";
  for (const auto& c : m.parameters) {
    s += "\n[[parameter]]  # calibrated; standard_error in the same unit (nan: unknown)\n";
    s += "name = " + toml_basic_string(c.name) + "\nunit = " + toml_basic_string(c.unit) + "\nvalue = " + n(c.value) +
         "\nstandard_error = " + n(c.standard_error) + "\n";
  }
  if (!m.correlation.empty()) {
    s += "\n[correlation]  # of the calibrated parameters' estimates, in [[parameter]] order\nparameters = [";
    for (std::size_t k = 0; k < m.parameters.size(); ++k) s += (k ? ", " : "") + toml_basic_string(m.parameters[k].name);
    s += "]\nmatrix = [";
    for (const auto& row : m.correlation) {
      s += "\n  [";
      for (std::size_t k = 0; k < row.size(); ++k) s += (k ? ", " : "") + n(row[k]);
      s += "],";
    }
    s += "\n]\n";
  }
  for (const auto& t : m.targets) {
    s += "\n[[target]]\nname = " + toml_basic_string(t.name) + "\nunit = " + toml_basic_string(t.unit) +
         "\nmeasured = " + n(t.measured) + "\nachieved = " + n(t.achieved) + "\n";
  }
  s += posterior_text(m.posterior);
  for (const auto& t : m.templates) {
    s += "\n[[template]]  # embedded cluster template: [x, y, z, r] (m) per sphere\n";
    s += "name = " + toml_basic_string(t.spheres.name) + "\nsource = " + toml_basic_string(t.source) +
         "\nsource_sha256 = " + toml_basic_string(t.source_sha256) + "\n";
    if (std::isfinite(t.spheres.envelope_volume))
      s += "envelope_volume_m3 = " + n(t.spheres.envelope_volume) + "  # the rock the spheres stand for: its mass is density x this\n";
    s += "spheres_m = [";
    for (std::size_t k = 0; k < t.spheres.size(); ++k)
      s += "\n  [" + n(t.spheres.positions[k].x()) + ", " + n(t.spheres.positions[k].y()) + ", " + n(t.spheres.positions[k].z()) + ", " +
           n(t.spheres.radii[k]) + "],";
    s += "\n]\n";
  }
  // The checksum line goes in as line 4, right after the header comment, and covers the rest.
  const std::size_t at = s.find("schema_version = ");
  const std::string sum = io::sha256_hex(s);
  return s.substr(0, at) + kChecksumPrefix + sum + "\"\n" + s.substr(at);
}

CalibratedMaterial parse_material_record(const std::string& text, const std::string& file,
                                         const RecordReadOptions& opt, std::vector<std::string>* notes) {
  const std::string label = record_label(opt, file);
  const auto [stored, covered] = split_checksum(text);
  if (!stored.empty()) {
    const std::string actual = io::sha256_hex(covered);
    if (stored != actual)
      throw InputError(file, 0, "checksum",
                       label + " is corrupted or truncated (stored sha256 " + stored.substr(0, 12) +
                           "..., content " + actual.substr(0, 12) + "...); not loaded");
  }
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw InputError(file, static_cast<long>(e.source().begin.line), "",
                     label + " is not valid TOML: " + std::string(e.description()));
  }
  const In in{file};
  const toml::node* sv = root.get("schema_version");
  if (!sv || !sv->is_integer()) in.fail(sv, "schema_version", label + ": expected an integer schema version");
  const long long schema = sv->value<long long>().value();
  CalibratedMaterial m;
  const std::filesystem::path base = std::filesystem::path(file).parent_path();
  if (schema == 0) {
    m = parse_v0(root, in);
    m.schema_version = kMaterialSchemaVersion;
    if (notes)
      notes->push_back(file + ": " + label + " has schema 0 (no checksum, not verified); migrated to schema " +
                       std::to_string(kMaterialSchemaVersion) + " on read (`bpmcal library add " + file +
                       " --force` rewrites it)");
  } else if (schema == kMaterialSchemaVersion) {
    if (stored.empty() && !opt.allow_draft)
      in.fail(nullptr, "checksum", label + " has no checksum: a draft, not a library record (bpmcal library add FILE writes one)");
    m = parse_v1(root, in, stored.empty(), base.empty() ? std::filesystem::path(".") : base);
  } else {
    in.fail(sv, "schema_version",
            label + ": schema " + std::to_string(schema) + " is not known to this bpmcal (it reads 0 to " +
                std::to_string(kMaterialSchemaVersion) + ")");
  }
  if (!opt.expected_name.empty() && m.name != opt.expected_name)
    in.fail(root.get("name"), "name", label + ": the file holds a record named '" + m.name + "'");
  if (std::string msg = validate(m); !msg.empty()) throw InputError(file, 0, "", label + ": " + msg);
  return m;
}

CalibratedMaterial read_material_record(const std::filesystem::path& path, const RecordReadOptions& opt,
                                        std::vector<std::string>* notes) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path.string(), 0, "", record_label(opt, path.string()) + ": cannot open the file");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_material_record(ss.str(), path.string(), opt, notes);
}

}  // namespace bpmcal::calib
