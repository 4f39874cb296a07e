#include "calibration/library/material_export.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "calibration/util/input_error.hpp"
#include "calibration/util/sha256.hpp"
#include "calibration/util/json.hpp"
#include "calibration/util/number_text.hpp"

namespace bpmcal::calib {

namespace {

using Kind = engine::StrengthDistribution::Kind;

std::string kind_name(Kind k) {
  switch (k) {
    case Kind::constant: return "constant";
    case Kind::uniform: return "uniform";
    case Kind::truncated_normal: return "truncated_normal";
    case Kind::weibull: return "weibull";
  }
  return "constant";
}

std::string yes_no(bool v) { return v ? "true" : "false"; }

std::string heights_text(const std::vector<double>& h) {
  std::string s;
  for (double v : h) s += (s.empty() ? "" : " ") + toml_number(v);
  return s;
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// Markdown table cells: one line, '|' escaped.
std::string md(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

std::string num(double v) { return format_number(v); }

struct Radii {
  double min = 0.0, max = 0.0;
};
Radii template_radii(const CalibratedMaterial& m) {
  Radii r{HUGE_VAL, 0.0};
  for (const auto& t : m.templates)
    for (double x : t.spheres.radii) {
      r.min = std::min(r.min, x);
      r.max = std::max(r.max, x);
    }
  if (r.max == 0.0) r.min = 0.0;
  return r;
}

// Single value of a strength distribution for a code that takes one (its mean).
double strength_value(const engine::StrengthDistribution& d) {
  return d.kind == Kind::constant ? d.value : engine::distribution_mean(d);
}

using nlohmann::ordered_json;

ordered_json reproduction_json(const CalibratedMaterial& m) {
  auto a = ordered_json::array();
  for (const auto& r : reproduction_settings(m))
    a.push_back({{"key", r.key}, {"value", r.value}, {"unit", r.unit}, {"how", r.how}});
  return a;
}

std::string reproduction_markdown(const CalibratedMaterial& m) {
  std::string s = "\n## Settings the calibrated behaviour depends on\n\n"
                  "The material reproduces its calibration targets only with these settings as well:\n\n"
                  "| setting | value | unit | how to reproduce it |\n|---|---|---|---|\n";
  for (const auto& r : reproduction_settings(m))
    s += "| " + r.key + " | " + md(r.value) + " | " + md(r.unit) + " | " + md(r.how) + " |\n";
  return s;
}

ordered_json protocol_json(const CalibratedMaterial& m) {
  ordered_json j;
  j["staircase"] = m.options.press.staircase;
  j["gravity"] = m.options.gravity;
  j["tests"] = json_value(m.plan.tests);
  j["seed"] = std::to_string(m.plan.seed);
  j["random_orientation"] = m.plan.random_orientation;
  j["resting_orientation"] = m.plan.resting_orientation;
  j["heights_m"] = json_value(m.plan.heights_m);
  return j;
}

ordered_json provenance_json(const MaterialProvenance& p) {
  ordered_json j;
  j["dataset_name"] = p.dataset_name;
  j["dataset_path"] = p.dataset_path;
  j["dataset_sha256"] = p.dataset_sha256;
  j["design_summary"] = p.design_summary;
  j["bpmcal_version"] = p.bpmcal_version;
  j["date"] = p.date;
  j["calibration_spec"] = p.calibration_spec;
  auto seeds = ordered_json::object();
  for (const auto& [k, v] : p.seeds) seeds[k] = std::to_string(v);
  j["seeds"] = std::move(seeds);
  auto history = ordered_json::array();
  for (const auto& r : p.objective_history) {
    history.push_back({{"evaluation", json_value(r.evaluation)}, {"stage", r.stage}, {"objective", json_value(r.objective)}});
  }
  j["objective_history"] = std::move(history);
  return j;
}

ordered_json templates_json(const CalibratedMaterial& m) {
  auto a = ordered_json::array();
  for (const auto& t : m.templates) {
    auto spheres = ordered_json::array();
    for (std::size_t k = 0; k < t.spheres.size(); ++k) {
      const auto& x = t.spheres.positions[k];
      spheres.push_back(json_value(std::vector<double>{x.x(), x.y(), x.z(), t.spheres.radii[k]}));
    }
    a.push_back({{"name", t.spheres.name}, {"source", t.source}, {"source_sha256", t.source_sha256},
                 {"provenance", template_source_text(t)}, {"spheres_m", std::move(spheres)}});
  }
  return a;
}

ordered_json posterior_json(const MaterialPosterior& p) {
  auto params = ordered_json::array();
  for (const auto& q : p.parameters)
    params.push_back({{"name", q.name}, {"unit", q.unit}, {"median", json_value(q.median)}, {"lower95", json_value(q.lower95)},
                      {"upper95", json_value(q.upper95)}, {"identified", q.identified}});
  auto combos = ordered_json::array();
  for (const auto& c : p.combinations)
    combos.push_back({{"label", c.label}, {"text", c.text}, {"median", json_value(c.median)}, {"lower95", json_value(c.lower95)},
                      {"upper95", json_value(c.upper95)}, {"half_width95", json_value(c.half_width95)},
                      {"lab_floor_half_width95", json_value(c.lab_floor_half_width95)}});
  return {{"samples", json_value(p.samples)}, {"max_r_hat", json_value(p.max_r_hat)}, {"parameters", std::move(params)},
          {"combinations", std::move(combos)}};
}

// The posterior's intervals and named products, for `library show`.
std::string posterior_markdown(const MaterialPosterior& p) {
  if (p.samples <= 0) return "";
  std::string s = "\n## Posterior (" + std::to_string(p.samples) + " draws, largest R-hat " + format_significant(p.max_r_hat, 3) +
                  ")\n\n| parameter | median | 2.5 % | 97.5 % | unit | identified |\n|---|---|---|---|---|---|\n";
  for (const auto& q : p.parameters)
    s += "| " + md(q.name) + " | " + format_significant(q.median, 4) + " | " + format_significant(q.lower95, 4) + " | " +
         format_significant(q.upper95, 4) + " | " + md(q.unit) + " | " +
         (q.identified ? "yes" : "no: the interval spans most of the range") + " |\n";
  if (!p.combinations.empty()) {
    s += "\n| group | best-known product | 95 % half-width (%) | the lab's floor (%) |\n|---|---|---|---|\n";
    for (const auto& c : p.combinations)
      s += "| " + md(c.label) + " | " + md(c.text) + " | " + format_fixed(100.0 * c.half_width95, 1) + " | " +
           (std::isfinite(c.lab_floor_half_width95) ? format_fixed(100.0 * c.lab_floor_half_width95, 1) : std::string("-")) + " |\n";
  }
  return s;
}

ordered_json material_json(const CalibratedMaterial& m) {
  ordered_json j;
  j["format"] = "bpmcal calibrated material " + std::to_string(m.schema_version);
  j["name"] = m.name;
  j["status"] = m.status;
  j["description"] = m.description;
  j["rock_description"] = m.rock_description;
  auto spb = ordered_json::array();
  for (const auto& r : record_numbers(m.material, m.options)) spb.push_back({{"key", r.key}, {"value", json_value(r.value)}, {"unit", r.unit}});
  j["spb_parameters"] = std::move(spb);
  j["strength_distributions"] = {{"sigma_c", kind_name(m.material.formation.sigma_c.kind)},
                                 {"tau_c", kind_name(m.material.formation.tau_c.kind)}};
  j["protocol"] = protocol_json(m);
  j["reproduce"] = reproduction_json(m);
  j["validity"] = {{"height_min_m", json_value(m.validity.height_min_m)},
                   {"height_max_m", json_value(m.validity.height_max_m)},
                   {"plate_speed_min_m_s", json_value(m.validity.plate_speed_min_m_s)},
                   {"plate_speed_max_m_s", json_value(m.validity.plate_speed_max_m_s)}};
  auto sizes = ordered_json::array();
  for (const auto& c : m.size_distribution) sizes.push_back({{"radius_m", json_value(c.radius_m)}, {"mass_fraction", json_value(c.mass_fraction)}});
  j["size_distribution"] = std::move(sizes);
  auto packing = ordered_json::object();
  for (const auto& [k, v] : m.packing) packing[k] = v;
  j["packing"] = std::move(packing);
  auto parameters = ordered_json::array();
  for (const auto& p : m.parameters) {
    parameters.push_back({{"name", p.name}, {"unit", p.unit}, {"value", json_value(p.value)}, {"standard_error", json_value(p.standard_error)}});
  }
  j["parameters"] = std::move(parameters);
  j["correlation"] = json_value(m.correlation);
  auto targets = ordered_json::array();
  for (const auto& t : m.targets) {
    targets.push_back({{"name", t.name}, {"unit", t.unit}, {"measured", json_value(t.measured)}, {"achieved", json_value(t.achieved)}});
  }
  j["targets"] = std::move(targets);
  if (m.posterior.samples > 0) j["posterior"] = posterior_json(m.posterior);
  j["provenance"] = provenance_json(m.provenance);
  j["templates"] = templates_json(m);
  return j;
}

std::string export_json(const CalibratedMaterial& m) { return json_text(material_json(m)); }

std::string export_csv(const CalibratedMaterial& m) {
  std::string s = "key,value,unit\n";
  for (const auto& e : record_entries(m)) s += csv_cell(e.key) + "," + csv_cell(e.text) + "," + csv_cell(e.unit) + "\n";
  // How to reproduce the settings the behaviour depends on: one text row each, after the values.
  for (const auto& r : reproduction_settings(m)) s += csv_cell("reproduce." + r.key) + "," + csv_cell(r.how) + ",\n";
  return s;
}

std::string export_markdown(const CalibratedMaterial& m) {
  std::string s = "# Material " + m.name + "\n\n";
  s += "- status: " + md(m.status) + "\n";
  if (!m.description.empty()) s += "- description: " + md(m.description) + "\n";
  if (!m.rock_description.empty()) s += "- rock: " + md(m.rock_description) + "\n";
  s += "\n## BPM and contact parameters (SI)\n\n| key | value | unit |\n|---|---|---|\n";
  for (const auto& r : record_numbers(m.material, m.options))
    s += "| " + r.key + " | " + num(r.value) + " | " + r.unit + " |\n";
  s += "| bond.sigma_c kind | " + kind_name(m.material.formation.sigma_c.kind) + " | |\n";
  s += "| bond.tau_c kind | " + kind_name(m.material.formation.tau_c.kind) + " | |\n";
  s += "| test.staircase | " + yes_no(m.options.press.staircase) + " | |\n";
  s += "| test.gravity | " + yes_no(m.options.gravity) + " | |\n";
  s += "| batch.tests | " + std::to_string(m.plan.tests) + " | |\n";
  s += "| batch.seed | " + std::to_string(m.plan.seed) + " | |\n";
  std::string hs;
  for (double h : m.plan.heights_m) hs += (hs.empty() ? "" : ", ") + num(1e3 * h);
  s += "| batch.heights | " + (hs.empty() ? std::string("as the templates") : hs) + " | mm |\n";
  s += reproduction_markdown(m);
  if (!m.parameters.empty()) {
    s += "\n## Calibrated parameters\n\n| parameter | value | standard error | unit |\n|---|---|---|---|\n";
    for (const auto& p : m.parameters)
      s += "| " + md(p.name) + " | " + num(p.value) + " | " + (std::isnan(p.standard_error) ? "unknown" : num(p.standard_error)) +
           " | " + md(p.unit) + " |\n";
  }
  if (!m.correlation.empty()) {
    s += "\n## Correlation of the estimates\n\n|";
    for (const auto& p : m.parameters) s += " | " + md(p.name);
    s += " |\n|---|";
    for (std::size_t k = 0; k < m.parameters.size(); ++k) s += "---|";
    s += "\n";
    for (std::size_t i = 0; i < m.correlation.size(); ++i) {
      s += "| " + md(m.parameters[i].name);
      for (double v : m.correlation[i]) s += " | " + format_fixed(v, 3);
      s += " |\n";
    }
  }
  if (!m.targets.empty()) {
    s += "\n## Targets\n\n| target | unit | measured | achieved | deviation (%) |\n|---|---|---|---|---|\n";
    for (const auto& t : m.targets)
      s += "| " + md(t.name) + " | " + md(t.unit) + " | " + num(t.measured) + " | " + num(t.achieved) + " | " +
           (t.measured != 0.0 ? format_fixed(100.0 * (t.achieved - t.measured) / std::abs(t.measured), 2) : "-") + " |\n";
  }
  s += posterior_markdown(m.posterior);
  const MaterialValidity& v = m.validity;
  s += "\n## Validity range\n\n";
  s += "- rock heights: " + (v.height_max_m > 0 ? num(1e3 * v.height_min_m) + " to " + num(1e3 * v.height_max_m) + " mm"
                                                 : std::string("not stated")) + "\n";
  s += "- plate speed: " + (v.plate_speed_max_m_s > 0 ? num(v.plate_speed_min_m_s) + " to " + num(v.plate_speed_max_m_s) + " m/s"
                                                      : std::string("not stated")) + "\n";
  if (!m.size_distribution.empty() || !m.packing.empty()) {
    s += "\n## Fraction size distribution and packing\n\n";
    for (const auto& c : m.size_distribution)
      s += "- radius " + num(1e3 * c.radius_m) + " mm: mass fraction " + num(c.mass_fraction) + "\n";
    for (const auto& [k, val] : m.packing) s += "- " + md(k) + ": " + md(val) + "\n";
  }
  s += "\n## Cluster templates (embedded)\n\n| template | spheres | source | source sha256 |\n|---|---|---|---|\n";
  for (const auto& t : m.templates)
    s += "| " + md(t.spheres.name) + " | " + std::to_string(t.spheres.size()) + " | " +
         (t.source.empty() ? md(template_source_text(t)) : md(t.source)) + " | " +
         (t.source_sha256.empty() ? std::string("-") : md(t.source_sha256)) + " |\n";
  const MaterialProvenance& p = m.provenance;
  s += "\n## MaterialProvenance\n\n";
  s += "- data set: " + md(p.dataset_name) + (p.dataset_path.empty() ? "" : " (" + md(p.dataset_path) + ")") + "\n";
  s += "- data set sha256: " + md(p.dataset_sha256) + "\n";
  s += "- design: " + md(p.design_summary) + "\n";
  s += "- bpmcal version: " + md(p.bpmcal_version) + ", date: " + md(p.date) + "\n";
  std::string seeds;
  for (const auto& [k, val] : p.seeds) seeds += (seeds.empty() ? "" : ", ") + k + " = " + std::to_string(val);
  s += "- seeds: " + (seeds.empty() ? std::string("none recorded") : md(seeds)) + "\n";
  if (!p.objective_history.empty()) {
    double best = HUGE_VAL;
    for (const auto& r : p.objective_history) best = std::min(best, r.objective);
    s += "- objective history: " + std::to_string(p.objective_history.size()) + " evaluations, best " + num(best) +
         ", last " + num(p.objective_history.back().objective) + "\n";
  }
  if (!p.calibration_spec.empty()) s += "\n### Calibration spec\n\n```toml\n" + p.calibration_spec + (p.calibration_spec.back() == '\n' ? "" : "\n") + "```\n";
  return s;
}

std::string export_edem(const CalibratedMaterial& m) {
  const SpbMaterial& mat = m.material;
  const auto& f = mat.formation;
  std::string s = "# EDEM parameter table: " + m.name + "\n\n";
  s += "Status: " + md(m.status) + "\n\n";
  s += "Hertz-Mindlin (no slip) with the Bonding / Bonding V2 model; bonds formed at one fixed time (t = 0 of the\n"
       "test) between every pair whose contact radii overlap. SI units.\n\n";
  s += "| EDEM section | EDEM parameter | value | unit | bpmcal key |\n|---|---|---|---|---|\n";
  auto row = [&](const std::string& sec, const std::string& name, double v, const std::string& unit, const std::string& key) {
    s += "| " + sec + " | " + name + " | " + num(v) + " | " + unit + " | " + key + " |\n";
  };
  for (const auto& [label, key, me] : {std::tuple<const char*, const char*, const engine::Material*>{"Bulk Material: rock", "rock", &mat.rock},
                                       {"Equipment Material: steel", "steel", &mat.steel}}) {
    row(label, "Poisson's Ratio", me->poisson, "-", std::string(key) + ".poisson");
    row(label, "Solid Density", me->density, "kg/m3", std::string(key) + ".density");
    row(label, "Shear Modulus", me->shear_modulus, "Pa", std::string(key) + ".shear_modulus");
  }
  for (const auto& [label, key, in] : {std::tuple<const char*, const char*, const engine::Interaction*>{"Interaction: rock-rock", "rock_rock", &mat.rock_rock},
                                       {"Interaction: rock-steel", "rock_steel", &mat.rock_steel}}) {
    row(label, "Coefficient of Restitution", in->restitution, "-", std::string(key) + ".restitution");
    row(label, "Coefficient of Static Friction", in->friction, "-", std::string(key) + ".friction");
    row(label, "Coefficient of Rolling Friction", in->rolling_friction, "-", std::string(key) + ".rolling_friction");
  }
  const std::string b = "Bonding (rock-rock)";
  row(b, "Normal Stiffness per unit Area", mat.bond.kn, "N/m3", "bond.kn");
  row(b, "Shear Stiffness per unit Area", mat.bond.ks, "N/m3", "bond.ks");
  row(b, "Critical Normal Stress", strength_value(f.sigma_c), "Pa", "bond.sigma_c");
  row(b, "Critical Shear Stress", strength_value(f.tau_c), "Pa", "bond.tau_c");
  if (f.radius_mode == engine::BondFormationParams::RadiusMode::absolute) {
    row(b, "Bonded Disk Radius", f.radius_absolute, "m", "bond.radius");
  } else {
    row(b + " V2", "Bonded Disk Scale", f.radius_multiplier, "-", "bond.radius_multiplier");
  }
  const std::string p = "Particle";
  row(p, "Contact Radius / Physical Radius", f.contact_factor, "-", "bond.contact_radius_factor");
  std::vector<double> radii;
  for (const auto& c : m.size_distribution) radii.push_back(c.radius_m);
  if (radii.empty()) {
    const Radii r = template_radii(m);
    radii = {r.min};
    if (r.max > r.min) radii.push_back(r.max);
  }
  for (double r : radii) {
    row(p + " (physical radius " + num(r) + " m)", "Contact Radius", f.contact_factor * r, "m",
        "bond.contact_radius_factor x radius");
    if (f.radius_mode == engine::BondFormationParams::RadiusMode::multiplier)
      row(b + " (smaller sphere radius " + num(r) + " m)", "Bonded Disk Radius", f.radius_multiplier * r, "m",
          "bond.radius_multiplier x radius");
  }
  s += "\n## Settings the calibrated behaviour depends on\n\n"
       "| setting | value | unit | how to reproduce it in EDEM |\n|---|---|---|---|\n";
  for (const auto& r : reproduction_settings(m))
    s += "| " + r.key + " | " + md(r.value) + " | " + md(r.unit) + " | " + md(r.how) + " |\n";
  s += "\n## Cluster templates\n\n";
  for (const auto& t : m.templates)
    s += "- " + md(t.spheres.name) + ", " + std::to_string(t.spheres.size()) + " spheres: " + template_source_text(t) + "\n";
  s += "\nNotes:\n";
  if (f.sigma_c.kind != Kind::constant || f.tau_c.kind != Kind::constant)
    s += "- a bond strength here is a distribution (" + kind_name(f.sigma_c.kind) + " / " + kind_name(f.tau_c.kind) +
         "); EDEM takes one value per interaction: the table gives its mean.\n";
  if (f.radius_mode == engine::BondFormationParams::RadiusMode::multiplier)
    s += "- bpmcal's bond disc radius is the multiplier x the smaller sphere radius of the pair, which is Bonding V2's\n"
         "  Bonded Disk Scale; for the Bonding model (one absolute Bonded Disk Radius) the rows per radius give it.\n";
  s += "- plate speed of the calibration " + num(m.options.press.speed) + " m/s, mass scale " + num(m.options.mass_scale) +
       ", gravity " + (m.options.gravity ? "on" : "off") + ".\n";
  return s;
}

}  // namespace

std::string template_source_text(const EmbeddedTemplate& t) {
  if (t.source.empty())
    return "no source file recorded (embedded from memory: generated, or pruned after reading); the record's "
           "spheres_m are the template";
  return t.source + (t.source_sha256.empty() ? std::string(" (sha256 not recorded)") : " (sha256 " + t.source_sha256 + ")");
}

std::vector<ReproductionSetting> reproduction_settings(const CalibratedMaterial& m) {
  const SpbOptions& o = m.options;
  std::vector<ReproductionSetting> v;
  v.push_back({"test.mass_scale", num(o.mass_scale), "-",
               o.mass_scale > 1.0
                   ? "every density was multiplied by " + num(o.mass_scale) +
                         " (the tables give the unscaled density): enter rock density x " + num(o.mass_scale) +
                         " as the solid density and the same plate speed, or recalibrate without mass scaling"
                   : "no mass scaling: enter the densities as given"});
  v.push_back({"test.local_damping", num(o.local_damping), "-",
               o.local_damping > 0.0
                   ? "Cundall local (non-viscous) damping alpha = " + num(o.local_damping) +
                         " on every sphere: each force and moment component is reduced by alpha |F| against its "
                         "velocity (Cundall 1987; PFC's local damping). EDEM has none built in: add it as a custom "
                         "body force through its API, F_k -= alpha |F_k| sign(v_k), or recalibrate with alpha = 0"
                   : "no local damping: none to add"});
  v.push_back({"bond.damping_ratio", num(m.material.bond.damping_ratio), "-",
               m.material.bond.damping_ratio > 0.0
                   ? "viscous dashpots in parallel with each bond spring, c = 2 zeta sqrt(k m*) with zeta = " +
                         num(m.material.bond.damping_ratio) +
                         " and m* the pair's reduced mass: EDEM's Bonding model has none, add them through its API"
                   : "no bond damping: the bonds are elastic until they break, as EDEM's Bonding model"});
  v.push_back({"test.dt_fraction", num(o.dt_fraction), "-",
               "the time step was " + num(o.dt_fraction) +
                   " of bpmcal's critical step of the bonded spheres (engine/bond_time_step.hpp: the smallest sphere "
                   "with its bonds' stiffness, not the Rayleigh step): use a fixed step no larger; check with "
                   "`bpmcal spb --time-step-check`"});
  v.push_back({"test.speed", num(o.press.speed), "m/s",
               std::string("top plate moved at this constant speed") + (o.press.staircase ? " in lab-like strokes" : "") +
                   " (check that it is quasi-static with `bpmcal spb --quasi-static`); another speed needs its own check"});
  v.push_back({"test.gravity", yes_no(o.gravity), "",
               o.gravity ? "gravity -9.81 m/s2 along the press axis" : "gravity off during the test: set it to 0"});
  return v;
}

std::vector<RecordEntry> record_entries(const CalibratedMaterial& m) {
  std::vector<RecordEntry> v;
  auto text = [&](const std::string& k, const std::string& t) { v.push_back({k, t, "", std::nan("")}); };
  auto number = [&](const std::string& k, double x, const std::string& unit) { v.push_back({k, toml_number(x), unit, x}); };
  text("schema_version", std::to_string(m.schema_version));
  text("name", m.name);
  text("status", m.status);
  text("description", m.description);
  text("rock_description", m.rock_description);
  for (const auto& r : record_numbers(m.material, m.options)) number(r.key, r.value, r.unit);
  text("bond.sigma_c.kind", kind_name(m.material.formation.sigma_c.kind));
  text("bond.tau_c.kind", kind_name(m.material.formation.tau_c.kind));
  text("test.staircase", yes_no(m.options.press.staircase));
  text("test.gravity", yes_no(m.options.gravity));
  number("batch.tests", m.plan.tests, "-");
  text("batch.seed", std::to_string(m.plan.seed));
  text("batch.random_orientation", yes_no(m.plan.random_orientation));
  text("batch.resting_orientation", yes_no(m.plan.resting_orientation));
  v.push_back({"batch.heights_m", heights_text(m.plan.heights_m), "m", std::nan("")});
  number("validity.height_min_m", m.validity.height_min_m, "m");
  number("validity.height_max_m", m.validity.height_max_m, "m");
  number("validity.plate_speed_min_m_s", m.validity.plate_speed_min_m_s, "m/s");
  number("validity.plate_speed_max_m_s", m.validity.plate_speed_max_m_s, "m/s");
  for (const auto& [k, val] : m.packing) text("packing." + k, val);
  for (std::size_t k = 0; k < m.size_distribution.size(); ++k) {
    const std::string key = "size_distribution." + std::to_string(k + 1);
    number(key + ".radius_m", m.size_distribution[k].radius_m, "m");
    number(key + ".mass_fraction", m.size_distribution[k].mass_fraction, "-");
  }
  for (const auto& t : m.templates) {
    const std::string key = "template." + t.spheres.name;
    number(key + ".spheres", static_cast<double>(t.spheres.size()), "-");
    text(key + ".spheres_sha256", io::sha256_hex(template_text(t.spheres)));
    text(key + ".source", t.source);
    text(key + ".source_sha256", t.source_sha256);
  }
  const MaterialProvenance& p = m.provenance;
  text("provenance.dataset_name", p.dataset_name);
  text("provenance.dataset_path", p.dataset_path);
  text("provenance.dataset_sha256", p.dataset_sha256);
  text("provenance.calibration_spec_sha256", p.calibration_spec.empty() ? "" : io::sha256_hex(p.calibration_spec));
  text("provenance.design_summary", p.design_summary);
  text("provenance.bpmcal_version", p.bpmcal_version);
  text("provenance.date", p.date);
  for (const auto& [k, val] : p.seeds) text("provenance.seeds." + k, std::to_string(val));
  number("provenance.objective_history.evaluations", static_cast<double>(p.objective_history.size()), "-");
  if (!p.objective_history.empty())
    number("provenance.objective_history.last", p.objective_history.back().objective, "-");
  for (const auto& c : m.parameters) {
    number("parameter." + c.name + ".value", c.value, c.unit);
    number("parameter." + c.name + ".standard_error", c.standard_error, c.unit);
  }
  for (std::size_t i = 0; i < m.correlation.size(); ++i)
    for (std::size_t j = i + 1; j < m.correlation[i].size(); ++j)
      number("correlation[" + m.parameters[i].name + "|" + m.parameters[j].name + "]", m.correlation[i][j], "-");
  for (const auto& t : m.targets) {
    number("target." + t.name + ".measured", t.measured, t.unit);
    number("target." + t.name + ".achieved", t.achieved, t.unit);
  }
  if (m.posterior.samples > 0) {
    number("posterior.samples", m.posterior.samples, "-");
    number("posterior.max_r_hat", m.posterior.max_r_hat, "-");
  }
  for (const auto& q : m.posterior.parameters) {
    const std::string key = "posterior." + q.name;
    number(key + ".median", q.median, q.unit);
    number(key + ".lower95", q.lower95, q.unit);
    number(key + ".upper95", q.upper95, q.unit);
    text(key + ".identified", yes_no(q.identified));
  }
  for (const auto& c : m.posterior.combinations) {
    const std::string key = "posterior.combination." + c.label;
    text(key + ".product", c.text);
    number(key + ".half_width95", c.half_width95, "-");
    number(key + ".lab_floor_half_width95", c.lab_floor_half_width95, "-");
  }
  return v;
}

std::vector<DiffRow> diff_materials(const CalibratedMaterial& a, const CalibratedMaterial& b) {
  const auto ea = record_entries(a), eb = record_entries(b);
  std::map<std::string, const RecordEntry*> mb;
  for (const auto& e : eb) mb[e.key] = &e;
  std::set<std::string> seen;
  std::vector<DiffRow> out;
  for (const auto& e : ea) {
    seen.insert(e.key);
    const auto it = mb.find(e.key);
    if (it == mb.end()) {
      out.push_back({e.key, e.text, "(absent)", e.unit, std::nan("")});
      continue;
    }
    const RecordEntry& o = *it->second;
    if (o.text == e.text) continue;
    DiffRow r{e.key, e.text, o.text, e.unit.empty() ? o.unit : e.unit, std::nan("")};
    if (std::isfinite(e.number) && std::isfinite(o.number) && e.number != 0.0)
      r.relative_change = (o.number - e.number) / std::abs(e.number);
    out.push_back(r);
  }
  for (const auto& e : eb)
    if (!seen.count(e.key)) out.push_back({e.key, "(absent)", e.text, e.unit, std::nan("")});
  return out;
}

ExportFormat parse_export_format(const std::string& name) {
  if (name == "toml") return ExportFormat::toml;
  if (name == "json") return ExportFormat::json;
  if (name == "csv") return ExportFormat::csv;
  if (name == "markdown" || name == "md") return ExportFormat::markdown;
  if (name == "edem") return ExportFormat::edem;
  throw InputError("", 0, "--format", "expected toml, json, csv, markdown or edem, found '" + name + "'");
}

std::string export_material(const CalibratedMaterial& m, ExportFormat f) {
  switch (f) {
    case ExportFormat::toml: return material_record_text(m);
    case ExportFormat::json: return export_json(m);
    case ExportFormat::csv: return export_csv(m);
    case ExportFormat::markdown: return export_markdown(m);
    case ExportFormat::edem: return export_edem(m);
  }
  return material_record_text(m);
}

}  // namespace bpmcal::calib
