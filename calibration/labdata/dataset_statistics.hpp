#pragma once
// Strength statistics of an analysed data set: what calibration matches and reports show.
// Uses the usable records only; broken rocks give strengths, unbroken ones right-censored
// lower bounds (they enter the Weibull fit, not the means).
#include <string>
#include <vector>

#include "calibration/labdata/curve_features.hpp"
#include "calibration/labdata/dataset_checks.hpp"
#include "calibration/labdata/descriptive_statistics.hpp"
#include "calibration/labdata/weibull_fit.hpp"

namespace bpmcal::calib {

struct DatasetStatistics {
  int records = 0, usable = 0, broken = 0, censored = 0, single = 0, sequential = 0, ambiguous = 0;
  int errors = 0, warnings = 0;
  Summary strength_Pa;           // broken rocks, thesis Eq. 19
  Summary critical_force_N;      // broken rocks
  Summary height_m;              // usable rocks
  Summary mass_kg;               // usable rocks with a mass
  Summary compression_at_break;  // broken rocks
  Summary secant_stiffness_N_per_m;
  Summary work_to_break_J;
  Correlation force_vs_height, force_vs_mass;  // broken rocks (thesis Figures 40, 41)
  PowerLawFit force_vs_height_fit;     // Fc (N) = a D(mm)^b ; b = 2 means no size effect
  PowerLawFit force_vs_mass_fit;       // Fc (N) = a m(g)^b ; b = 2/3 means no size effect
  PowerLawFit strength_vs_height_fit;  // sigma (MPa) = a D(mm)^b ; the size-effect exponent
  WeibullFit weibull;                  // strengths in Pa, unbroken rocks censored
  GoodnessOfFit goodness;              // broken rocks against the fit
  std::vector<WeibullPlotRow> weibull_plot;
  CurveFeatureSummary curve_features;  // usable broken rocks, bootstrap errors (curve_features.hpp)
};

DatasetStatistics dataset_statistics(const DatasetAnalysis& an, double confidence = 0.95);

}  // namespace bpmcal::calib
