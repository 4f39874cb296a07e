#include "engine/wall.hpp"

#include <algorithm>
#include <cmath>

namespace bpmcal::engine {

using V = Eigen::Vector3d;

Wall Wall::infinite_plane(const V& point, const V& n) {
  Wall w;
  w.shape = Shape::plane;
  w.origin = point;
  w.normal = n.normalized();
  // Any unit vector orthogonal to the normal.
  const V t = std::abs(w.normal.x()) < 0.9 ? V::UnitX() : V::UnitY();
  w.u = (t - t.dot(w.normal) * w.normal).normalized();
  return w;
}

Wall Wall::rectangle(const V& centre, const V& n, const V& u_axis, double hu, double hv) {
  Wall w = infinite_plane(centre, n);
  w.u = (u_axis - u_axis.dot(w.normal) * w.normal).normalized();
  w.half_u = hu;
  w.half_v = hv;
  return w;
}

Wall Wall::cylinder_inner(const V& base, const V& axis, double r, double length, bool cb, bool ct) {
  Wall w;
  w.shape = Shape::cylinder;
  w.origin = base;
  w.normal = axis.normalized();
  const V t = std::abs(w.normal.x()) < 0.9 ? V::UnitX() : V::UnitY();
  w.u = (t - t.dot(w.normal) * w.normal).normalized();
  w.radius = r;
  w.length = length;
  w.cap_bottom = cb;
  w.cap_top = ct;
  return w;
}

WallProximity wall_proximity(const Wall& w, int patch, const V& x) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const V o = w.origin + w.displacement;
  const V d = x - o;
  if (w.shape == Wall::Shape::plane) {
    const double h = d.dot(w.normal);
    if (!w.finite()) return {h, w.normal};
    const V vv = w.v_axis();
    const double a = std::clamp(d.dot(w.u), -w.half_u, w.half_u);
    const double b = std::clamp(d.dot(vv), -w.half_v, w.half_v);
    const V r = d - a * w.u - b * vv;  // from the nearest rectangle point to x
    const double dist = r.norm();
    if (dist > 0) return {dist, r / dist};
    return {0.0, w.normal};
  }
  // Cylinder: inner side surface and the two caps.
  const double s = d.dot(w.normal);
  const V radial = d - s * w.normal;
  const double rho = radial.norm();
  // The tube and its caps are thin shells, touchable from either side (a sphere outside the
  // tube is pushed outwards, not through it).
  switch (patch) {
    case 0:
      if (s >= 0.0 && s <= w.length && rho > 0.0) {
        const V out = radial / rho;
        return rho <= w.radius ? WallProximity{w.radius - rho, -out} : WallProximity{rho - w.radius, out};
      }
      return {inf, w.normal};
    case 1:
      if (w.cap_bottom && rho <= w.radius) return s >= 0.0 ? WallProximity{s, w.normal} : WallProximity{-s, -w.normal};
      return {inf, w.normal};
    default:
      if (w.cap_top && rho <= w.radius) {
        const double h = w.length - s;
        return h >= 0.0 ? WallProximity{h, -w.normal} : WallProximity{-h, w.normal};
      }
      return {inf, w.normal};
  }
}

}  // namespace bpmcal::engine
