#include "engine/geometry/carving.hpp"

namespace bpmcal::engine {

std::vector<std::size_t> carve(const std::vector<Eigen::Vector3d>& x, const Shape& shape, const Pose& pose) {
  std::vector<std::size_t> inside;
  const Aabb box = placed_bounds(shape, pose);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if ((x[i] - box.lo).minCoeff() < 0.0 || (box.hi - x[i]).minCoeff() < 0.0) continue;
    if (shape.contains(pose.to_local(x[i]))) inside.push_back(i);
  }
  return inside;
}

Aabb placed_bounds(const Shape& shape, const Pose& pose) {
  const Aabb local = shape.bounds();
  Aabb out;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner((k & 1) ? local.hi.x() : local.lo.x(), (k & 2) ? local.hi.y() : local.lo.y(),
                                 (k & 4) ? local.hi.z() : local.lo.z());
    const Eigen::Vector3d w = pose.to_world(corner);
    if (k == 0) out.lo = out.hi = w;
    out.lo = out.lo.cwiseMin(w);
    out.hi = out.hi.cwiseMax(w);
  }
  return out;
}

}  // namespace bpmcal::engine
