#pragma once
// DatasetView: what the report shows of a single-particle-breakage data set, in the units the
// report prints (mm, g, N, MPa). It is filled from the calibration layer's data set, detection
// and statistics (dataset_adapter.hpp) — or, in tests, by hand — so that the pictures do not
// depend on how the numbers were obtained, and lab and virtual data sets render identically.
#include <string>
#include <vector>

namespace bpmcal::reports {

struct SpecimenView {
  std::string id;
  double height_mm = 0;          // plate gap at the contact threshold
  double mass_g = 0;             // NaN when not weighed
  double critical_force_N = 0;   // detected main breakage; for an unbroken rock the largest force
  double strength_MPa = 0;       // Hiramatsu–Oka, thesis Eq. 19; NaN when unbroken
  bool broken = true;            // false: right-censored (unbroken at the compression limit)
  bool sequential = false;       // breakage mode: a chip before the main fracture
  bool ambiguous = false;        // detection flagged the record
};

struct CurveView {
  std::string id;
  std::vector<double> displacement_mm;  // since contact
  std::vector<double> force_N;
  double peak_displacement_mm = 0;      // at the detected critical force (NaN: unbroken)
  double peak_force_N = 0;
};

// Two-parameter Weibull fit of strength, F(s) = 1 - exp(-(s / s0)^m), by maximum likelihood with
// right censoring. Uncertainty as the asymptotic covariance of (m, ln s0) (the inverse observed
// information), from which the report draws a pointwise band (delta method on
// y = ln(-ln(1-F)) = m (ln s - ln s0); Meeker & Escobar 1998, section 8.4).
struct WeibullView {
  double modulus = 0;                 // m (–)
  double scale_MPa = 0;               // s0
  double var_m = 0, var_ln_s0 = 0, cov_m_ln_s0 = 0;
  double modulus_lo = 0, modulus_hi = 0, scale_lo_MPa = 0, scale_hi_MPa = 0;  // intervals
  double confidence = 0.95;
  double ks_statistic = 0, ks_p = -1;  // Kolmogorov–Smirnov (p < 0: not given)
  double ad_statistic = -1;            // Anderson–Darling A2* (< 0: not given)
  double ad_critical_5 = -1;           // its 5 % critical value (D'Agostino & Stephens 1986)
  // Plotting positions of the broken specimens (censoring-adjusted median ranks).
  std::vector<double> plot_strength_MPa, plot_F;
};

// Power law Fc = a x^b fitted on log–log axes (thesis Figures 40–41: force against height and
// against mass), with the correlation of log Fc and log x.
struct PowerLawView {
  double coefficient = 0;  // a, in N / (x unit)^b
  double exponent = 0;     // b
  double r = 0;            // correlation coefficient of the logs
  std::string x_unit;      // "mm" or "g"
};

struct FindingView {
  std::string severity;  // "error", "warning", "note"
  std::string record;    // id, or "" for the data set as a whole
  std::string where;     // file:line:column, or ""
  std::string message;
};

// What a data set is, from its dataset.toml (synthetic, provenance, [generator];
// calibration/labdata/dataset_folder.hpp): the texts about it follow. A synthetic reconstruction
// is what `bpmcal data synth` writes (generator.command); virtual tests are what `bpmcal spb` and
// the calibration's best/ write (provenance "... virtual SPB test"); any other synthetic set is
// "synthetic".
enum class DatasetKind { lab, reconstruction, synthetic, virtual_tests };

struct DatasetView {
  std::string name, description, rock, source;  // source: the folder or file read
  DatasetKind kind = DatasetKind::lab;
  std::string provenance, rig;     // dataset.toml's texts
  std::string generator_command;   // generator.command ("" when none)
  std::string plate_programme;     // generator.plate_programme of virtual tests ("" when none)
  double density_kg_m3 = 0;
  double contact_threshold_N = 50, compression_limit = 0.10;
  std::vector<SpecimenView> specimens;
  std::vector<CurveView> curves;
  // Strength statistics over the broken specimens (has_statistics false: not computed).
  bool has_statistics = false;
  double mean_MPa = 0, sd_MPa = 0, median_MPa = 0, q10_MPa = 0, q90_MPa = 0;
  WeibullView weibull;
  bool has_weibull = false;
  PowerLawView force_vs_height, force_vs_mass;
  bool has_force_vs_height = false, has_force_vs_mass = false;
  std::vector<FindingView> findings;
};

}  // namespace bpmcal::reports
