#pragma once
// Lenth's method for unreplicated two-level designs (Lenth 1989, Technometrics 31, 469-473):
//   s0  = 1.5 median |c_j|
//   PSE = 1.5 median { |c_j| : |c_j| < 2.5 s0 }           pseudo standard error
//   ME  = t_{1 - alpha/2, d} PSE,  d = m / 3              margin of error
//   SME = t_{gamma, d} PSE,  gamma = (1 + (1 - alpha)^(1/m)) / 2   simultaneous margin
// with c_j the m effect estimates. Half-normal plot coordinates (Daniel 1959): the i-th smallest
// |c| against Phi^-1(0.5 + 0.5 (i - 0.5) / m).
#include <string>
#include <vector>

namespace bpmcal::doe {

struct LenthResult {
  int m = 0;           // number of effects
  double s0 = 0, pse = 0, d = 0, me = 0, sme = 0, alpha = 0.05;
};

LenthResult lenth(const std::vector<double>& effects, double alpha = 0.05);

struct HalfNormalPoint {
  std::string term;
  double abs_effect;
  double quantile;  // half-normal score
};

std::vector<HalfNormalPoint> half_normal_points(const std::vector<std::string>& terms, const std::vector<double>& effects);

double median(std::vector<double> v);

}  // namespace bpmcal::doe
