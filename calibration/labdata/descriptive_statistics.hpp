#pragma once
// Descriptive statistics, correlation and power-law (log-log) fits for the strength tables
// (thesis Figures 40-41: critical force against height and against mass).
#include <utility>
#include <vector>

namespace bpmcal::calib {

struct Summary {
  int n = 0;
  double mean = 0.0, sd = 0.0;  // sd with n - 1
  double min = 0.0, max = 0.0, median = 0.0;
  std::vector<std::pair<double, double>> quantiles;  // (p, value)
};

// Quantile of sorted data, linear interpolation between order statistics (Hyndman & Fan 1996,
// type 7, the default of R and NumPy).
double quantile_sorted(const std::vector<double>& sorted, double p);

// Quantiles at 0.05, 0.10, 0.25, 0.50, 0.75, 0.90, 0.95.
Summary summarize(std::vector<double> values);

struct Correlation {
  int n = 0;
  double pearson = 0.0;
  double spearman = 0.0;  // Pearson of the mid-ranks
};
Correlation correlate(const std::vector<double>& x, const std::vector<double>& y);

// y = prefactor * x^exponent by least squares on (ln x, ln y).
struct PowerLawFit {
  int n = 0;
  double exponent = 0.0, exponent_se = 0.0;
  double prefactor = 0.0;  // in the units of y per unit of x^exponent
  double r_squared = 0.0;
};
PowerLawFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace bpmcal::calib
