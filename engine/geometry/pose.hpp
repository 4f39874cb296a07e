#pragma once
// A rigid placement with uniform scale: world = position + rotation * (scale * local). Used for
// selection spaces (a shape placed over a packing) and for cluster instances (thesis 3.2.3).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace bpmcal::engine {

struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();            // (m)
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // unit quaternion
  double scale = 1.0;                                            // (-), > 0

  Eigen::Vector3d to_world(const Eigen::Vector3d& local) const { return position + rotation * (scale * local); }
  Eigen::Vector3d to_local(const Eigen::Vector3d& world) const {
    return (rotation.conjugate() * (world - position)) / scale;
  }
};

}  // namespace bpmcal::engine
