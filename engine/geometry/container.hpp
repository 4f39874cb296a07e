#pragma once
// The container a packing is made in (thesis 3.2.1 i: a cylinder around the origin, so that a
// rock shape placed at the origin is surrounded by spheres). A cylinder's axis is z; both kinds
// are centred on the origin.
#include <Eigen/Core>
#include <string>

namespace bpmcal::engine {

struct Container {
  enum class Kind { cylinder, box } kind = Kind::cylinder;
  double radius = 0.03;  // cylinder radius (m)
  double height = 0.06;  // cylinder height (m), from -height/2 to +height/2
  Eigen::Vector3d half_extents{0.03, 0.03, 0.03};  // box half extents (m)

  double volume() const;  // (m^3)
  Eigen::Vector3d lo() const;
  Eigen::Vector3d hi() const;
  // Smallest inner width (m): a sphere of radius r fits only if 2 r < min_width().
  double min_width() const;
  // Moves the centre of a sphere of radius r to the nearest point where the sphere lies
  // entirely inside (a projection onto the shrunk container).
  void confine(Eigen::Vector3d& x, double r) const;
  // The container moved inward by `margin` (m) on every side (sizes clamped at 0).
  Container shrunk(double margin) const;
  bool contains(const Eigen::Vector3d& x) const;
  std::string validate() const;  // empty when valid
  std::string describe() const;  // e.g. "cylinder radius 0.03 m height 0.06 m"
};

}  // namespace bpmcal::engine
