#pragma once
// Analytic selection spaces, centred on their local origin; a cylinder's axis is local z.
#include "engine/geometry/shape.hpp"

namespace bpmcal::engine {

class SphereShape final : public Shape {
public:
  explicit SphereShape(double radius) : r_(radius) {}
  bool contains(const Eigen::Vector3d& p) const override { return p.squaredNorm() < r_ * r_; }
  double volume() const override;
  Aabb bounds() const override;
  std::string describe() const override;

private:
  double r_;  // radius (local units)
};

class EllipsoidShape final : public Shape {
public:
  explicit EllipsoidShape(const Eigen::Vector3d& semi_axes) : a_(semi_axes) {}
  bool contains(const Eigen::Vector3d& p) const override { return p.cwiseQuotient(a_).squaredNorm() < 1.0; }
  double volume() const override;
  Aabb bounds() const override;
  std::string describe() const override;

private:
  Eigen::Vector3d a_;  // semi-axes along local x, y, z
};

class BoxShape final : public Shape {
public:
  explicit BoxShape(const Eigen::Vector3d& half_extents) : h_(half_extents) {}
  bool contains(const Eigen::Vector3d& p) const override { return (p.cwiseAbs() - h_).maxCoeff() < 0.0; }
  double volume() const override;
  Aabb bounds() const override;
  std::string describe() const override;

private:
  Eigen::Vector3d h_;  // half extents
};

class CylinderShape final : public Shape {
public:
  CylinderShape(double radius, double height) : r_(radius), h_(height) {}
  bool contains(const Eigen::Vector3d& p) const override {
    return p.x() * p.x() + p.y() * p.y() < r_ * r_ && std::abs(p.z()) < 0.5 * h_;
  }
  double volume() const override;
  Aabb bounds() const override;
  std::string describe() const override;

private:
  double r_, h_;  // radius, full height (from -h/2 to h/2)
};

}  // namespace bpmcal::engine
