#include "engine/geometry/cluster_template.hpp"

#include <cstdlib>
#include <numbers>

namespace bpmcal::engine {

double ClusterTemplate::solid_volume() const {
  double v = 0.0;
  for (double r : radii) v += r * r * r;
  return 4.0 / 3.0 * std::numbers::pi * v;
}

Eigen::Vector3d ClusterTemplate::volume_centre() const {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  double v = 0.0;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const double w = radii[i] * radii[i] * radii[i];
    m += w * positions[i];
    v += w;
  }
  return v > 0.0 ? Eigen::Vector3d(m / v) : Eigen::Vector3d::Zero();
}

double envelope_volume_in(const std::string& text) {
  static const std::string key = "envelope volume ";
  const std::size_t at = text.find(key);
  if (at == std::string::npos) return std::numeric_limits<double>::quiet_NaN();
  const char* begin = text.c_str() + at + key.size();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin || std::string(end).rfind(" m^3", 0) != 0) return std::numeric_limits<double>::quiet_NaN();
  return v;
}

}  // namespace bpmcal::engine
