#include "calibration/calibrate/parameter_ridge.hpp"

#include <cmath>

namespace bpmcal::calib {

std::vector<ParameterRidge> parameter_ridges(const std::vector<double>& values, const std::vector<double>& se,
                                             const std::vector<std::vector<double>>& correlation,
                                             double min_correlation, double max_relative_se) {
  std::vector<ParameterRidge> out;
  const std::size_t p = values.size();
  if (se.size() != p || correlation.size() != p) return out;
  for (std::size_t i = 0; i < p; ++i)
    for (std::size_t j = i + 1; j < p; ++j) {
      if (correlation[i].size() != p) return out;
      const double r = correlation[i][j];
      if (!(std::abs(r) >= min_correlation) || !(values[i] > 0.0) || !(values[j] > 0.0)) continue;
      const double si = se[i] / values[i], sj = se[j] / values[j];
      if (!(si > 0.0) || !(sj > 0.0) || !(si <= max_relative_se) || !(sj <= max_relative_se)) continue;
      ParameterRidge g;
      const bool i_worse = si >= sj;
      g.a = static_cast<int>(i_worse ? i : j);
      g.b = static_cast<int>(i_worse ? j : i);
      g.relative_se_a = i_worse ? si : sj;
      g.relative_se_b = i_worse ? sj : si;
      g.correlation = r;
      g.exponent = -r * g.relative_se_a / g.relative_se_b;
      g.value = values[static_cast<std::size_t>(g.a)] * std::pow(values[static_cast<std::size_t>(g.b)], g.exponent);
      g.relative_se = g.relative_se_a * std::sqrt(std::max(0.0, 1.0 - r * r));
      out.push_back(g);
    }
  return out;
}

}  // namespace bpmcal::calib
