#include "engine/wall_motion.hpp"

#include <algorithm>

namespace bpmcal::engine {

namespace {
using V = Eigen::Vector3d;

// Index k with times[k] <= t < times[k+1], or -1 before the first knot, n-1 after the last.
long segment(const std::vector<double>& times, double t) {
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  return static_cast<long>(it - times.begin()) - 1;
}

V lerp(const std::vector<double>& ts, const std::vector<V>& vs, long k, double t) {
  const double s = (t - ts[k]) / (ts[k + 1] - ts[k]);
  return vs[k] + s * (vs[k + 1] - vs[k]);
}
}  // namespace

V WallMotion::displacement(double t) const {
  switch (kind) {
    case Kind::fixed:
      return V::Zero();
    case Kind::constant_velocity:
      return velocity * t;
    case Kind::displacement_program: {
      if (values.empty()) return V::Zero();
      const long k = segment(times, t);
      if (k < 0) return values.front();
      if (k >= static_cast<long>(times.size()) - 1) return values.back();
      return lerp(times, values, k, t);
    }
    case Kind::velocity_program: {
      if (values.empty()) return V::Zero();
      // Integral of the piecewise-linear velocity from t = 0 (trapezoids are exact).
      V d = V::Zero();
      double t0 = 0.0;
      V v0 = velocity_at(0.0);
      for (std::size_t k = 0; k < times.size() && times[k] < t; ++k) {
        if (times[k] <= t0) continue;
        d += 0.5 * (v0 + values[k]) * (times[k] - t0);
        t0 = times[k];
        v0 = values[k];
      }
      const V vt = velocity_at(t);
      d += 0.5 * (v0 + vt) * (t - t0);
      return d;
    }
  }
  return V::Zero();
}

V WallMotion::velocity_at(double t) const {
  switch (kind) {
    case Kind::fixed:
      return V::Zero();
    case Kind::constant_velocity:
      return velocity;
    case Kind::velocity_program: {
      if (values.empty()) return V::Zero();
      const long k = segment(times, t);
      if (k < 0) return values.front();
      if (k >= static_cast<long>(times.size()) - 1) return values.back();
      return lerp(times, values, k, t);
    }
    case Kind::displacement_program: {
      if (values.size() < 2) return V::Zero();
      const long k = segment(times, t);
      if (k < 0 || k >= static_cast<long>(times.size()) - 1) return V::Zero();
      return (values[k + 1] - values[k]) / (times[k + 1] - times[k]);
    }
  }
  return V::Zero();
}

}  // namespace bpmcal::engine
