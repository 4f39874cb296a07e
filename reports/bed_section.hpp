#pragma once
// The particle bed (piston-and-die) part of a report (issue 8): a `bpmcal bed` output folder
// (data/bed/README.md, "Output"), optionally against one record of a lab bed data set:
//  - piston force and pressure against bed strain (measured and simulated);
//  - the product's cumulative passing curve on log size (measured product, simulated product and
//    the simulated feed);
//  - t10 against specific energy (the simulated analysis points; the lab record's one point);
//  - broken bonds against time (settling included).
// A campaign with bed targets adds the same section for its best_bed/ folder against the lab
// record it was calibrated to.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "reports/figure.hpp"
#include "reports/html_report.hpp"

namespace bpmcal::reports {

struct BedCurve {
  std::vector<double> strain;        // (-)
  std::vector<double> force_kN;
  std::vector<double> pressure_MPa;  // empty without a die diameter
};

struct BedView {
  std::string name;        // the simulated folder's data set name
  std::string source;      // its path
  BedCurve sim;
  std::vector<double> time_ms, broken_bonds;           // series.csv
  std::vector<double> energy_J_kg, t10_percent;        // t10_energy.csv (fragments' exact masses)
  std::vector<double> t10_sieved_percent;              // read from the sieved fragments (empty in older folders)
  std::vector<double> sieve_mm, passing_percent;       // product (pan left out)
  std::vector<double> feed_sieve_mm, feed_passing_percent;
  double bed_height_mm = 0, mass_g = 0, final_energy_J_kg = 0, final_t10_percent = 0;
  double t10_reference_mm = 0;
  // The lab record (has_lab false without one).
  bool has_lab = false;
  std::string lab_name, lab_record, lab_source;
  BedCurve lab;
  std::vector<double> lab_sieve_mm, lab_passing_percent;
  double lab_energy_J_kg = 0, lab_t10_percent = 0;  // NaN when not known
};

// Reads a `bpmcal bed` output folder and, when given, record `record` (empty: the first) of a lab
// bed data set. InputError (file:line: key: what) for a missing file or a bad row.
BedView read_bed_view(const std::filesystem::path& sim_dir, const std::optional<std::filesystem::path>& lab_dir,
                      const std::string& record = "");

// The figures on their own (tests read their SVG).
Figure bed_force_figure(const BedView& v);
Figure bed_pressure_figure(const BedView& v);
Figure bed_product_figure(const BedView& v);
Figure bed_t10_figure(const BedView& v);
Figure bed_bonds_figure(const BedView& v);

void add_bed_section(HtmlReport& report, const BedView& v, const std::string& heading = "Particle bed test");

}  // namespace bpmcal::reports
