#pragma once
// Rigid walls: planes (a finite rectangle, or an infinite half-space) and cylinders (the inner
// surface, optionally capped at either end). A wall translates by its prescribed motion and
// accumulates the force and torque the spheres exert on it: these are the measured signals of
// every virtual test. Walls have the mass and radius of infinity in the contact law.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products on Vec3
#include <cstdint>
#include <limits>
#include <string>

#include "engine/wall_motion.hpp"

namespace bpmcal::engine {

struct Wall {
  enum class Shape { plane, cylinder };
  Shape shape = Shape::plane;
  std::string name;
  std::uint32_t material = 1;  // index into the material table (default steel)

  // plane: a point on it and the unit normal pointing to the side the spheres are on. An
  // infinite plane is a half-space: everything behind it is solid. A finite plane is the
  // rectangle origin + a*u + b*v, |a| <= half_u, |b| <= half_v, touchable from both sides.
  // cylinder: origin is a point on the axis, normal the unit axis direction; the tube at
  // `radius` spans axial coordinates [0, length] from origin; caps close either end. Tube and
  // caps are thin shells (spheres are meant to be inside; one outside is kept outside).
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();           // (m)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();          // unit (-)
  Eigen::Vector3d u = Eigen::Vector3d::UnitX();               // plane in-plane axis, unit (-)
  double half_u = std::numeric_limits<double>::infinity();    // (m)
  double half_v = std::numeric_limits<double>::infinity();    // (m)
  double radius = 0;                                          // cylinder (m)
  double length = std::numeric_limits<double>::infinity();    // cylinder (m)
  bool cap_bottom = false;  // cylinder: a disc at axial 0 facing +normal
  bool cap_top = false;     // cylinder: a disc at axial `length` facing -normal

  WallMotion motion;

  // State and signals, updated by the World.
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();  // from the start (m)
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // (m/s)
  Eigen::Vector3d force = Eigen::Vector3d::Zero();         // force of the spheres on the wall (N)
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();        // about the current origin (N m)
  double work = 0;  // work done by the wall on the spheres since the start (J)

  bool finite() const { return std::isfinite(half_u) || std::isfinite(half_v); }
  Eigen::Vector3d v_axis() const { return normal.cross(u); }

  static Wall infinite_plane(const Eigen::Vector3d& point, const Eigen::Vector3d& n);
  static Wall rectangle(const Eigen::Vector3d& centre, const Eigen::Vector3d& n,
                        const Eigen::Vector3d& u_axis, double half_u, double half_v);
  static Wall cylinder_inner(const Eigen::Vector3d& base, const Eigen::Vector3d& axis, double r,
                             double length, bool cap_bottom, bool cap_top);
};

// A wall is made of patches, each a smooth surface with its own contact (a sphere in the corner
// of a capped cylinder touches the side and the floor at once): a plane has one patch; a
// cylinder has three: 0 side, 1 bottom cap, 2 top cap.
inline int wall_patch_count(const Wall& w) { return w.shape == Wall::Shape::plane ? 1 : 3; }

// The nearest point of patch `patch` of `w` (at its current displacement) to a sphere centre
// `x`: the gap (distance of `x` from the surface, negative when `x` is behind an infinite plane;
// cylinder patches are thin shells, touchable from both sides) and the unit normal pointing from
// the surface towards `x`. A patch
// that `x` cannot touch (beyond a cylinder's ends, a disabled cap) gives an infinite gap.
struct WallProximity {
  double gap;
  Eigen::Vector3d n;
};
WallProximity wall_proximity(const Wall& w, int patch, const Eigen::Vector3d& x);

}  // namespace bpmcal::engine
