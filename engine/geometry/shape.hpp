#pragma once
// A selection space (thesis 3.2.1 vii): a closed solid in its own local frame, asked whether a
// point is inside. Analytic shapes (sphere, ellipsoid, box, cylinder) and closed triangle meshes
// (mesh_shape.hpp) share this interface; a Pose places one in the world.
#include <Eigen/Dense>
#include <string>

namespace bpmcal::engine {

struct Aabb {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
  Eigen::Vector3d extent() const { return hi - lo; }
};

class Shape {
public:
  virtual ~Shape() = default;
  // True when the local point p is inside the solid. Points on the surface may go either way.
  virtual bool contains(const Eigen::Vector3d& p) const = 0;
  virtual double volume() const = 0;  // (local units^3)
  virtual Aabb bounds() const = 0;    // local axis-aligned bounding box
  virtual std::string describe() const = 0;
};

}  // namespace bpmcal::engine
