#include "doe/lenth.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "doe/design_error.hpp"
#include "doe/special_functions.hpp"

namespace bpmcal::doe {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

LenthResult lenth(const std::vector<double>& effects, double alpha) {
  if (effects.size() < 2) throw DesignError("Lenth's method needs at least 2 effects");
  LenthResult r;
  r.alpha = alpha;
  r.m = static_cast<int>(effects.size());
  std::vector<double> a;
  for (double e : effects) a.push_back(std::fabs(e));
  r.s0 = 1.5 * median(a);
  std::vector<double> trimmed;
  for (double x : a)
    if (x < 2.5 * r.s0) trimmed.push_back(x);
  r.pse = 1.5 * median(trimmed);
  r.d = r.m / 3.0;
  r.me = t_quantile(1.0 - alpha / 2.0, r.d) * r.pse;
  const double gamma = 0.5 * (1.0 + std::pow(1.0 - alpha, 1.0 / r.m));
  r.sme = t_quantile(gamma, r.d) * r.pse;
  return r;
}

std::vector<HalfNormalPoint> half_normal_points(const std::vector<std::string>& terms, const std::vector<double>& effects) {
  std::vector<std::size_t> idx(effects.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return std::fabs(effects[a]) < std::fabs(effects[b]); });
  std::vector<HalfNormalPoint> out;
  const double m = static_cast<double>(effects.size());
  for (std::size_t i = 0; i < idx.size(); ++i)
    out.push_back({terms[idx[i]], std::fabs(effects[idx[i]]), normal_quantile(0.5 + 0.5 * (static_cast<double>(i) + 0.5) / m)});
  return out;
}

}  // namespace bpmcal::doe
