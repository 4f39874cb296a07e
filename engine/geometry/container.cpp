#include "engine/geometry/container.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace bpmcal::engine {

double Container::volume() const {
  if (kind == Kind::cylinder) return std::numbers::pi * radius * radius * height;
  return 8.0 * half_extents.prod();
}

Eigen::Vector3d Container::lo() const {
  if (kind == Kind::cylinder) return {-radius, -radius, -0.5 * height};
  return -half_extents;
}

Eigen::Vector3d Container::hi() const { return -lo(); }

double Container::min_width() const {
  if (kind == Kind::cylinder) return std::min(2.0 * radius, height);
  return 2.0 * half_extents.minCoeff();
}

void Container::confine(Eigen::Vector3d& x, double r) const {
  if (kind == Kind::cylinder) {
    const double rho = std::hypot(x[0], x[1]);
    const double lim = radius - r;
    if (rho > lim) {
      const double s = lim / rho;
      x[0] *= s;
      x[1] *= s;
    }
    x[2] = std::clamp(x[2], -0.5 * height + r, 0.5 * height - r);
    return;
  }
  for (int d = 0; d < 3; ++d) x[d] = std::clamp(x[d], -half_extents[d] + r, half_extents[d] - r);
}

Container Container::shrunk(double margin) const {
  Container c = *this;
  c.radius = std::max(0.0, radius - margin);
  c.height = std::max(0.0, height - 2.0 * margin);
  c.half_extents = (half_extents.array() - margin).cwiseMax(0.0);
  return c;
}

bool Container::contains(const Eigen::Vector3d& x) const {
  if (kind == Kind::cylinder) return x[0] * x[0] + x[1] * x[1] <= radius * radius && std::abs(x[2]) <= 0.5 * height;
  return (x.cwiseAbs() - half_extents).maxCoeff() <= 0.0;
}

std::string Container::validate() const {
  std::ostringstream e;
  if (kind == Kind::cylinder) {
    if (!(radius > 0.0)) e << "container radius = " << radius << " m must be > 0";
    else if (!(height > 0.0)) e << "container height = " << height << " m must be > 0";
  } else if (!(half_extents.minCoeff() > 0.0)) {
    e << "container box sizes must be > 0 (got " << 2 * half_extents[0] << ", " << 2 * half_extents[1] << ", "
      << 2 * half_extents[2] << " m)";
  }
  return e.str();
}

std::string Container::describe() const {
  std::ostringstream s;
  if (kind == Kind::cylinder) s << "cylinder radius " << radius << " m height " << height << " m";
  else s << "box " << 2 * half_extents[0] << " x " << 2 * half_extents[1] << " x " << 2 * half_extents[2] << " m";
  return s.str();
}

}  // namespace bpmcal::engine
