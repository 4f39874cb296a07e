#include "engine/geometry/analytic_shapes.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace bpmcal::engine {

double SphereShape::volume() const { return 4.0 / 3.0 * std::numbers::pi * r_ * r_ * r_; }
Aabb SphereShape::bounds() const { return {Eigen::Vector3d::Constant(-r_), Eigen::Vector3d::Constant(r_)}; }
std::string SphereShape::describe() const {
  std::ostringstream s;
  s << "sphere radius " << r_;
  return s.str();
}

double EllipsoidShape::volume() const { return 4.0 / 3.0 * std::numbers::pi * a_.prod(); }
Aabb EllipsoidShape::bounds() const { return {-a_, a_}; }
std::string EllipsoidShape::describe() const {
  std::ostringstream s;
  s << "ellipsoid semi-axes " << a_[0] << " " << a_[1] << " " << a_[2];
  return s.str();
}

double BoxShape::volume() const { return 8.0 * h_.prod(); }
Aabb BoxShape::bounds() const { return {-h_, h_}; }
std::string BoxShape::describe() const {
  std::ostringstream s;
  s << "box " << 2 * h_[0] << " x " << 2 * h_[1] << " x " << 2 * h_[2];
  return s.str();
}

double CylinderShape::volume() const { return std::numbers::pi * r_ * r_ * h_; }
Aabb CylinderShape::bounds() const { return {{-r_, -r_, -0.5 * h_}, {r_, r_, 0.5 * h_}}; }
std::string CylinderShape::describe() const {
  std::ostringstream s;
  s << "cylinder radius " << r_ << " height " << h_;
  return s.str();
}

}  // namespace bpmcal::engine
