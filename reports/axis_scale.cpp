#include "reports/axis_scale.hpp"

#include <cmath>
#include <limits>

namespace bpmcal::reports {

bool scale_accepts(ScaleKind kind, double value) {
  if (!std::isfinite(value)) return false;
  switch (kind) {
    case ScaleKind::linear: return true;
    case ScaleKind::log10: return value > 0.0;
    case ScaleKind::weibull: return value > 0.0 && value < 1.0;
  }
  return false;
}

double scale_transform(ScaleKind kind, double value) {
  if (!scale_accepts(kind, value)) return std::numeric_limits<double>::quiet_NaN();
  switch (kind) {
    case ScaleKind::linear: return value;
    case ScaleKind::log10: return std::log10(value);
    // log1p keeps precision for small F, where 1 - F rounds.
    case ScaleKind::weibull: return std::log(-std::log1p(-value));
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double scale_inverse(ScaleKind kind, double t) {
  switch (kind) {
    case ScaleKind::linear: return t;
    case ScaleKind::log10: return std::pow(10.0, t);
    case ScaleKind::weibull: return -std::expm1(-std::exp(t));
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double AxisMap::operator()(double value) const {
  const double t0 = scale_transform(kind, lo);
  const double t1 = scale_transform(kind, hi);
  const double t = scale_transform(kind, value);
  return pixel_lo + (t - t0) / (t1 - t0) * (pixel_hi - pixel_lo);
}

}  // namespace bpmcal::reports
