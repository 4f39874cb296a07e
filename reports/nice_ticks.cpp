#include "reports/nice_ticks.hpp"

#include <algorithm>
#include <cmath>

#include "reports/number_format.hpp"

namespace bpmcal::reports {
namespace {

// Relative slack when snapping a range end to a multiple of the step, so that 0.3 / 0.1 =
// 2.9999999999999996 still counts as on the grid.
constexpr double kSnap = 1e-9;

int floor_log10(double v) { return static_cast<int>(std::floor(std::log10(v) + kSnap)); }

}  // namespace

double nice_step(double raw_step) {
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw_step)));
  const double m = raw_step / magnitude;
  const double nice = m < 1.5 ? 1.0 : m < 3.0 ? 2.0 : m < 7.0 ? 5.0 : 10.0;
  return nice * magnitude;
}

std::string tick_label(double value, double step) {
  if (std::abs(value) < step * kSnap) return "0";
  const int step_exp = floor_log10(step);
  const double mag = std::abs(value);
  if (mag >= 1e6 || step < 1e-4) {
    const int digits = std::max(1, floor_log10(mag) - step_exp + 1);
    return format_significant(value, digits);
  }
  return format_fixed(value, std::max(0, -step_exp));
}

Ticks linear_ticks(double lo, double hi, int target) {
  if (hi < lo) std::swap(lo, hi);
  if (hi == lo) {
    // A constant: show one unit around it (or 10 % of its size).
    const double half = lo == 0.0 ? 1.0 : 0.1 * std::abs(lo);
    lo -= half;
    hi += half;
  }
  target = std::max(target, 1);
  const double step = nice_step((hi - lo) / target);
  const double k0 = std::floor(lo / step + kSnap);
  const double k1 = std::ceil(hi / step - kSnap);
  Ticks t;
  t.lo = k0 * step;
  t.hi = k1 * step;
  for (double k = k0; k <= k1 + 0.5; k += 1.0) {
    const double v = k * step;  // integer multiples: no drift from repeated addition
    t.values.push_back(v);
    t.labels.push_back(tick_label(v, step));
  }
  return t;
}

Ticks log10_ticks(double lo, double hi, int target) {
  if (hi < lo) std::swap(lo, hi);
  if (hi == lo) {
    lo /= 2.0;
    hi *= 2.0;
  }
  target = std::max(target, 1);
  const int e0 = static_cast<int>(std::floor(std::log10(lo) + kSnap));
  const int e1 = static_cast<int>(std::ceil(std::log10(hi) - kSnap));
  Ticks t;
  if (e1 - e0 >= 2 && std::log10(hi / lo) >= 1.5) {
    const int stride = std::max(1, (e1 - e0 + target - 1) / target);
    const int first = static_cast<int>(std::floor(static_cast<double>(e0) / stride)) * stride;
    const int last = static_cast<int>(std::ceil(static_cast<double>(e1) / stride)) * stride;
    t.lo = std::pow(10.0, first);
    t.hi = std::pow(10.0, last);
    for (int e = first; e <= last; e += stride) {
      t.values.push_back(std::pow(10.0, e));
      t.labels.push_back(format_significant(std::pow(10.0, e), 1));
      if (stride == 1 && e < last) {
        for (int m = 2; m <= 9; ++m) t.minor.push_back(m * std::pow(10.0, e));
      }
    }
    return t;
  }
  // The 1-2-5 sequence from one decade below to one above the data.
  std::vector<double> seq;
  for (int e = e0 - 1; e <= e1; ++e) {
    for (double m : {1.0, 2.0, 5.0}) seq.push_back(m * std::pow(10.0, e));
  }
  const double slack = 1.0 + kSnap;
  double a = seq.front(), b = seq.back();
  for (double v : seq) {
    if (v <= lo * slack) a = v;
  }
  for (auto it = seq.rbegin(); it != seq.rend(); ++it) {
    if (*it >= hi / slack) b = *it;
  }
  for (double v : seq) {
    if (v >= a / slack && v <= b * slack) {
      t.values.push_back(v);
      t.labels.push_back(format_significant(v, 1));
    }
  }
  if (t.values.size() >= 3) {
    t.lo = a;
    t.hi = b;
    return t;
  }
  // Less than half a decade: linear nice ticks, placed on the log scale.
  t = linear_ticks(lo, hi, std::max(2, target - 1));
  if (t.lo <= 0.0) {
    t.lo = lo;
    t.labels.erase(t.labels.begin());
    t.values.erase(t.values.begin());
  }
  return t;
}

Ticks weibull_ticks(double lo, double hi, double min_separation) {
  if (hi < lo) std::swap(lo, hi);
  // Conventional probabilities of Weibull paper, most important first.
  static const std::vector<std::vector<double>> priority = {
      {0.001, 0.01, 0.1, 0.5, 0.9, 0.99, 0.999, 0.0001, 0.9999},
      {0.02, 0.05, 0.2, 0.3, 0.7, 0.95},
      {0.002, 0.005, 0.4, 0.6, 0.8, 0.98, 0.995, 0.0002, 0.0005, 0.9995, 0.998}};
  std::vector<double> all;
  for (const auto& level : priority) all.insert(all.end(), level.begin(), level.end());
  std::sort(all.begin(), all.end());

  Ticks t;
  t.lo = all.front();
  t.hi = all.back();
  for (double v : all) {
    if (v <= lo * (1.0 + kSnap)) t.lo = v;
  }
  for (auto it = all.rbegin(); it != all.rend(); ++it) {
    if (*it >= hi * (1.0 - kSnap)) t.hi = *it;
  }
  std::vector<double> chosen = {t.lo, t.hi};
  auto far_enough = [&](double v) {
    const double tv = scale_transform(ScaleKind::weibull, v);
    return std::all_of(chosen.begin(), chosen.end(), [&](double c) {
      return std::abs(scale_transform(ScaleKind::weibull, c) - tv) >= min_separation;
    });
  };
  for (const auto& level : priority) {
    for (double v : level) {
      if (v > t.lo && v < t.hi && far_enough(v)) chosen.push_back(v);
    }
  }
  std::sort(chosen.begin(), chosen.end());
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  for (double v : chosen) {
    t.values.push_back(v);
    t.labels.push_back(format_fixed(v * 100.0, 4));
  }
  return t;
}

}  // namespace bpmcal::reports
