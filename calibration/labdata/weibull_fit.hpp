#pragma once
// Two-parameter Weibull distribution of strength, F(x) = 1 - exp(-(x / scale)^shape), fitted by
// maximum likelihood with right censoring: a rock unbroken at the compression limit says only
// that its strength exceeds the value reached (Lawless, "Statistical Models and Methods for
// Lifetime Data", 2003, section 5.2).
//
//   log L = r ln k - r k ln s + (k - 1) sum_f ln x - sum_all (x / s)^k     (r failures)
//   d/ds = 0  ->  s^k = sum_all x^k / r                                  (closed form given k)
//   d/dk = 0  ->  sum_all x^k ln x / sum_all x^k - 1/k - mean_f ln x = 0  (monotone in k)
// The shape equation is solved by bisection on ln k (on data divided by the geometric mean of
// the failures, so that powers neither overflow nor underflow), the scale then in closed form.
// Confidence intervals: Wald on log k and log s from the observed information, and likelihood
// ratio (profile likelihood) intervals, chi-square(1) at the chosen level.
#include <string>
#include <vector>

namespace bpmcal::calib {

struct WeibullFit {
  bool ok = false;
  std::string message;          // why not ok
  int failures = 0, censored = 0;
  double shape = 0.0;           // k (Weibull modulus)
  double scale = 0.0;           // s, same unit as the data
  double log_likelihood = 0.0;
  double confidence = 0.95;
  double shape_se = 0.0, scale_se = 0.0;  // from the observed information
  double shape_wald_lo = 0.0, shape_wald_hi = 0.0, scale_wald_lo = 0.0, scale_wald_hi = 0.0;
  double shape_lr_lo = 0.0, shape_lr_hi = 0.0, scale_lr_lo = 0.0, scale_lr_hi = 0.0;
  double mean = 0.0;            // s Gamma(1 + 1/k)
  double median = 0.0;          // s (ln 2)^(1/k)
};

double weibull_cdf(double x, double shape, double scale);
double weibull_log_likelihood(const std::vector<double>& failures, const std::vector<double>& censored, double shape,
                              double scale);
// Closed-form MLE of the scale for a known shape (with censoring).
double weibull_scale_for_shape(const std::vector<double>& failures, const std::vector<double>& censored, double shape);

// likelihood_ratio = false skips the profile-likelihood intervals (left NaN): the calibration's
// targets read the estimates and their observed-information errors only, and the profiles cost
// most of a fit (bootstrap of the screening: 3,600 fits).
WeibullFit fit_weibull(const std::vector<double>& failures, const std::vector<double>& censored, double confidence = 0.95,
                       bool likelihood_ratio = true);

// Standard normal quantile (inverse of Phi), by bisection on erfc: accurate to ~1e-14.
double normal_quantile(double p);

struct GoodnessOfFit {
  int n = 0;
  double ks_D = 0.0;          // Kolmogorov-Smirnov statistic
  double ks_p = 0.0;          // asymptotic p-value with Stephens' (1970) small-sample factor
  double ad_A2 = 0.0;         // Anderson-Darling statistic
  double ad_A2_star = 0.0;    // A2 (1 + 0.2 / sqrt n): Weibull with estimated parameters
  double ad_critical_5 = 0.757;  // D'Agostino & Stephens (1986) table 4.17, 5 % level
  bool ad_reject_5 = false;
};

// KS and AD of a complete sample against a fully given Weibull distribution. With a censored
// fit, pass the failures only (the report says so): their p-values then are approximate.
GoodnessOfFit goodness_of_fit(std::vector<double> sample, double shape, double scale);

// Kolmogorov distribution tail: P(K > lambda) = 2 sum_{j>=1} (-1)^(j-1) exp(-2 j^2 lambda^2).
double kolmogorov_q(double lambda);

// One row of a Weibull plot: x = ln(value), y = ln(-ln(1 - F)) with F the median rank of
// Bernard, (i - 0.3) / (n + 0.4), on Johnson's adjusted rank i when there is censoring.
struct WeibullPlotRow {
  double value = 0.0;
  double adjusted_rank = 0.0;
  double median_rank = 0.0;
  double x = 0.0, y = 0.0;
  double fitted_F = 0.0, fitted_y = 0.0;
};
std::vector<WeibullPlotRow> weibull_plot(const std::vector<double>& failures, const std::vector<double>& censored,
                                         double shape, double scale);

}  // namespace bpmcal::calib
