#include "reports/bed_section.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "calibration/labdata/bed_dataset.hpp"
#include "calibration/util/input_error.hpp"
#include "reports/colour.hpp"
#include "reports/number_format.hpp"

namespace bpmcal::reports {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

std::string fmt(double v, int sig = 4) { return std::isfinite(v) ? format_significant(v, sig) : std::string("–"); }

// A numeric CSV with a header (the tables `bpmcal bed` writes): the columns asked for, by name.
std::map<std::string, std::vector<double>> read_columns(const fs::path& file, const std::vector<std::string>& names) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), 0, "", "cannot read (is this a bpmcal bed output folder?)");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) header.push_back(c);
  }
  std::vector<int> at;
  for (const auto& n : names) {
    const auto it = std::find(header.begin(), header.end(), n);
    if (it == header.end()) throw InputError(file.string(), 1, n, "missing column");
    at.push_back(static_cast<int>(it - header.begin()));
  }
  std::map<std::string, std::vector<double>> out;
  for (const auto& n : names) out[n];
  long row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    for (std::size_t k = 0; k < names.size(); ++k) {
      const auto i = static_cast<std::size_t>(at[k]);
      char* end = nullptr;
      const double v = i < cells.size() ? std::strtod(cells[i].c_str(), &end) : 0.0;
      if (i >= cells.size() || end == cells[i].c_str() || *end != '\0')
        throw InputError(file.string(), row, names[k], "expected a number");
      out[names[k]].push_back(v);
    }
  }
  return out;
}

BedCurve curve_of(const calib::BedRecord& r, double die_m) {
  BedCurve c;
  if (!(r.bed_height_m > 0.0)) return c;
  const double area = std::isfinite(die_m) && die_m > 0 ? 0.25 * kPi * die_m * die_m : 0.0;
  for (std::size_t k = 0; k < r.force_N.size(); ++k) {
    c.strain.push_back(r.displacement_m[k] / r.bed_height_m);
    c.force_kN.push_back(1e-3 * r.force_N[k]);
    if (area > 0) c.pressure_MPa.push_back(1e-6 * r.force_N[k] / area);
  }
  return c;
}

void passing_of(const calib::SieveAnalysis& s, std::vector<double>& mm, std::vector<double>& pass) {
  const std::vector<double> p = s.passing_percent();
  for (std::size_t k = 0; k < s.sieve_m.size(); ++k) {
    if (!(s.sieve_m[k] > 0)) continue;
    mm.push_back(1e3 * s.sieve_m[k]);
    pass.push_back(p[k]);
  }
}

double die_of(const calib::BedRecord& r, const calib::BedDatasetInfo& info) {
  return std::isfinite(r.die_diameter_m) ? r.die_diameter_m : info.die_diameter_m;
}

const std::string kSim = "#0072b2";  // Okabe–Ito blue: simulated
const std::string kLab = "#d55e00";  // vermilion: measured

}  // namespace

BedView read_bed_view(const fs::path& sim_dir, const std::optional<fs::path>& lab_dir, const std::string& record) {
  BedView v;
  v.source = sim_dir.string();
  const calib::BedDataset sim = calib::read_bed_dataset(sim_dir);
  if (sim.records.empty()) throw InputError((sim_dir / "index.csv").string(), 0, "id", "no record in the bed folder");
  const calib::BedRecord& r = sim.records.front();
  v.name = sim.info.name;
  v.sim = curve_of(r, die_of(r, sim.info));
  v.bed_height_mm = 1e3 * r.bed_height_m;
  v.mass_g = 1e3 * r.mass_kg;
  if (r.has_product) passing_of(r.product, v.sieve_mm, v.passing_percent);
  if (r.has_feed) passing_of(r.feed, v.feed_sieve_mm, v.feed_passing_percent);
  v.t10_reference_mm = 1e3 * r.t10_reference_m;
  auto series = read_columns(sim_dir / "series.csv", {"time_s", "broken_bonds"});
  for (double t : series["time_s"]) v.time_ms.push_back(1e3 * t);
  v.broken_bonds = series["broken_bonds"];
  auto t10 = read_columns(sim_dir / "t10_energy.csv", {"specific_energy_J_kg", "t10_percent"});
  v.energy_J_kg = t10["specific_energy_J_kg"];
  v.t10_percent = t10["t10_percent"];
  {
    // Folders written before the column existed have no sieved t10.
    std::ifstream in(sim_dir / "t10_energy.csv");
    std::string header;
    std::getline(in, header);
    if (header.find("t10_sieved_percent") != std::string::npos)
      v.t10_sieved_percent = read_columns(sim_dir / "t10_energy.csv", {"t10_sieved_percent"})["t10_sieved_percent"];
  }
  v.final_energy_J_kg = v.energy_J_kg.empty() ? std::nan("") : v.energy_J_kg.back();
  v.final_t10_percent = v.t10_percent.empty() ? std::nan("") : v.t10_percent.back();
  if (lab_dir) {
    const calib::BedDataset lab = calib::read_bed_dataset(*lab_dir);
    std::size_t k = 0;
    if (!record.empty()) {
      k = lab.records.size();
      for (std::size_t i = 0; i < lab.records.size(); ++i)
        if (lab.records[i].id == record) k = i;
      if (k == lab.records.size())
        throw InputError((*lab_dir / "index.csv").string(), 0, "id", "no record '" + record + "' in the lab bed data set");
    }
    if (lab.records.empty()) throw InputError((*lab_dir / "index.csv").string(), 0, "id", "no record in the lab bed data set");
    const calib::BedRecord& m = lab.records[k];
    const calib::BedDatasetAnalysis an = calib::analyse_bed_dataset(lab);
    v.has_lab = true;
    v.lab_name = lab.info.name;
    v.lab_record = m.id;
    v.lab_source = lab_dir->string();
    v.lab = curve_of(m, die_of(m, lab.info));
    if (m.has_product) passing_of(m.product, v.lab_sieve_mm, v.lab_passing_percent);
    v.lab_energy_J_kg = an.records[k].specific_energy_J_kg;
    v.lab_t10_percent = an.records[k].t10_percent;
  }
  return v;
}

Figure bed_force_figure(const BedView& v) {
  Figure f("Piston force against bed strain", {"Bed strain ε (%)"}, {"Piston force F (kN)", ScaleKind::linear, {}, {}, true});
  auto pct = [](std::vector<double> e) {
    for (double& x : e) x *= 100.0;
    return e;
  };
  if (v.has_lab && !v.lab.strain.empty())
    f.line("measured (" + v.lab_record + ")", pct(v.lab.strain), v.lab.force_kN, {.colour = kLab, .dash = "6 3"});
  f.line("simulated", pct(v.sim.strain), v.sim.force_kN, {.colour = kSim});
  return f;
}

Figure bed_pressure_figure(const BedView& v) {
  Figure f("Piston pressure against bed strain", {"Bed strain ε (%)"},
           {"Pressure p = F / A (MPa)", ScaleKind::linear, {}, {}, true});
  auto pct = [](std::vector<double> e) {
    for (double& x : e) x *= 100.0;
    return e;
  };
  if (v.has_lab && !v.lab.pressure_MPa.empty())
    f.line("measured (" + v.lab_record + ")", pct(v.lab.strain), v.lab.pressure_MPa, {.colour = kLab, .dash = "6 3"});
  if (!v.sim.pressure_MPa.empty()) f.line("simulated", pct(v.sim.strain), v.sim.pressure_MPa, {.colour = kSim});
  return f;
}

Figure bed_product_figure(const BedView& v) {
  Figure f("Product size distribution", {"Sieve size (mm)", ScaleKind::log10},
           {"Passing (%)", ScaleKind::linear, 0.0, 100.0});
  if (!v.feed_sieve_mm.empty())
    f.line("feed (simulated)", v.feed_sieve_mm, v.feed_passing_percent, {.colour = kMuted, .dash = "2 3", .marker = Marker::none});
  if (v.has_lab && !v.lab_sieve_mm.empty()) {
    f.line("measured product", v.lab_sieve_mm, v.lab_passing_percent, {.colour = kLab, .dash = "6 3"});
    f.scatter("", v.lab_sieve_mm, v.lab_passing_percent, {.colour = kLab, .marker = Marker::square, .marker_size_px = 3.5});
  }
  f.line("simulated product", v.sieve_mm, v.passing_percent, {.colour = kSim});
  f.scatter("", v.sieve_mm, v.passing_percent, {.colour = kSim, .marker = Marker::circle, .marker_size_px = 3.5});
  return f;
}

Figure bed_t10_figure(const BedView& v) {
  Figure f("t10 against specific energy", {"Specific energy E (J/kg)", ScaleKind::linear, {}, {}, true},
           {"t10 (%)", ScaleKind::linear, {}, {}, true});
  f.line("simulated (fragments)", v.energy_J_kg, v.t10_percent, {.colour = kSim});
  f.scatter("", v.energy_J_kg, v.t10_percent, {.colour = kSim, .marker_size_px = 3.0});
  if (!v.t10_sieved_percent.empty())
    f.line("simulated (sieved, as the lab)", v.energy_J_kg, v.t10_sieved_percent, {.colour = kSim, .dash = "3 3"});
  if (v.has_lab && std::isfinite(v.lab_energy_J_kg) && std::isfinite(v.lab_t10_percent))
    f.scatter("measured (" + v.lab_record + ")", {v.lab_energy_J_kg}, {v.lab_t10_percent},
              {.colour = kLab, .marker = Marker::diamond, .marker_size_px = 6.0});
  return f;
}

Figure bed_bonds_figure(const BedView& v) {
  Figure f("Broken bonds during compression", {"Time t (ms)"}, {"Broken bonds (–)", ScaleKind::linear, {}, {}, true});
  f.steps("simulated", v.time_ms, v.broken_bonds, {.colour = kSim});
  return f;
}

void add_bed_section(HtmlReport& r, const BedView& v, const std::string& heading) {
  r.section(heading);
  r.paragraph("Piston-and-die bed test " + v.name + " (" + v.source + ")" +
              (v.has_lab ? " against record " + v.lab_record + " of the lab bed data set " + v.lab_name + " (" +
                               v.lab_source + ")."
                         : ", without a lab record."));
  Table t;
  t.caption = "Bed test results (t10 at a reference size of " + fmt(v.t10_reference_mm, 4) + " mm).";
  t.columns = {{"Quantity", "", false}, {"Simulated", "", true}, {"Measured", "", true}, {"Unit", "", false}};
  auto last = [](const std::vector<double>& x) { return x.empty() ? std::nan("") : x.back(); };
  auto maxof = [](const std::vector<double>& x) { return x.empty() ? std::nan("") : *std::max_element(x.begin(), x.end()); };
  t.rows.push_back({"Bed height at the contact threshold", fmt(v.bed_height_mm), "", "mm"});
  t.rows.push_back({"Bed mass", fmt(v.mass_g), "", "g"});
  t.rows.push_back({"Maximum piston force", fmt(maxof(v.sim.force_kN)), v.has_lab ? fmt(maxof(v.lab.force_kN)) : "", "kN"});
  t.rows.push_back({"Maximum bed strain", fmt(100.0 * last(v.sim.strain)), v.has_lab ? fmt(100.0 * maxof(v.lab.strain)) : "", "%"});
  t.rows.push_back({"Specific energy", fmt(v.final_energy_J_kg), v.has_lab ? fmt(v.lab_energy_J_kg) : "", "J/kg"});
  t.rows.push_back({"t10", fmt(v.final_t10_percent), v.has_lab ? fmt(v.lab_t10_percent) : "", "%"});
  t.rows.push_back({"Broken bonds", fmt(last(v.broken_bonds), 6), "", "–"});
  r.table(t);
  const Figure force = bed_force_figure(v), pressure = bed_pressure_figure(v), product = bed_product_figure(v),
               t10 = bed_t10_figure(v), bonds = bed_bonds_figure(v);
  r.figures({&force, &pressure},
            {"Piston force against bed strain (strain = piston travel since the contact threshold / bed height).",
             "Piston pressure (force / die area) against bed strain."});
  r.figures({&product, &t10},
            {"Cumulative passing of the product (fragments sieved by equivalent diameter) and of the feed.",
             "t10 (percent finer than reference / 10) at each fragment analysis against the specific energy (piston "
             "work / bed mass): from the fragments' masses, and read from them sieved on the product sieves as a lab "
             "reads its product (the calibration compares that one); the lab gives one point, its final product."});
  r.figure(bonds, "Bonds broken since formation (settling included) against time, from the contact threshold on.");
}

}  // namespace bpmcal::reports
