#pragma once
// Which combination of two correlated parameters the data do fix. When two calibrated
// parameters correlate strongly (bond strength and bond radius multiplier both set the critical
// bond force, sigma_c x pi (m R)^2: Potyondy & Cundall 2004, eq. 7), their standard errors are
// those of a ridge: each alone is poorly known, a product of powers of the two is well known.
// In logarithms, x = ln a, y = ln b, with relative standard errors s_a, s_b and correlation r,
// the variance of x + e y, s_a^2 + e^2 s_b^2 + 2 e r s_a s_b, is least at e = -r s_a / s_b,
// where it is s_a^2 (1 - r^2) (the regression of x on y). So a x b^e is the combination known
// best, to a relative standard error s_a sqrt(1 - r^2). First order (small relative errors).
#include <string>
#include <vector>

namespace bpmcal::calib {

struct ParameterRidge {
  int a = 0, b = 0;            // indices into the parameter list: a is the one known worse alone
  double correlation = 0.0;    // of the two estimates
  double exponent = 0.0;       // e in a x b^e
  double value = 0.0;          // a x b^e at the estimates (units of a times units of b^e)
  double relative_se = 0.0;    // of that combination
  double relative_se_a = 0.0, relative_se_b = 0.0;  // of each alone
};

// Every pair with |correlation| >= min_correlation whose values are both positive and whose
// relative standard errors are both at most max_relative_se (beyond it the logarithms are not
// linear over the error, and the first-order combination means little), a the one with the
// larger relative standard error. values, se: natural units; correlation: p x p.
std::vector<ParameterRidge> parameter_ridges(const std::vector<double>& values, const std::vector<double>& se,
                                             const std::vector<std::vector<double>>& correlation,
                                             double min_correlation = 0.9, double max_relative_se = 0.5);

}  // namespace bpmcal::calib
