#include "engine/geometry/mesh_shape.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace bpmcal::engine {

namespace {

// Twice the signed area of (u, v, p) in the (x, y) plane, antisymmetric in u, v bit for bit.
double orient(const Eigen::Vector3d& u, const Eigen::Vector3d& v, const Eigen::Vector3d& p) {
  const bool swap = (v.x() < u.x()) || (v.x() == u.x() && v.y() < u.y());
  const Eigen::Vector3d& a = swap ? v : u;
  const Eigen::Vector3d& b = swap ? u : v;
  const double d = (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
  return swap ? -d : d;
}

// Sunday's crossing contribution of the directed edge u -> v to the winding number around p.
int crossing(const Eigen::Vector3d& u, const Eigen::Vector3d& v, const Eigen::Vector3d& p) {
  if (u.y() <= p.y()) {
    if (v.y() > p.y() && orient(u, v, p) > 0.0) return 1;
  } else if (v.y() <= p.y() && orient(u, v, p) < 0.0) {
    return -1;
  }
  return 0;
}

}  // namespace

MeshShape::MeshShape(TriangleMesh mesh) : mesh_(std::move(mesh)) {
  box_ = mesh_.bounds();
  volume_ = std::abs(mesh_.signed_volume());
  const std::size_t nt = mesh_.triangles.size();
  const Eigen::Vector3d ext = box_.extent().cwiseMax(1e-300);
  // About two triangles per cell on average, cells roughly square.
  const double cells = std::max(1.0, 0.5 * static_cast<double>(nt));
  const double aspect = ext.x() / ext.y();
  gx_ = std::clamp(static_cast<int>(std::sqrt(cells * aspect)), 1, 1024);
  gy_ = std::clamp(static_cast<int>(std::sqrt(cells / aspect)), 1, 1024);
  inv_hx_ = gx_ / ext.x();
  inv_hy_ = gy_ / ext.y();
  std::vector<std::uint32_t> count(static_cast<std::size_t>(gx_) * gy_ + 1, 0);
  tri_zmax_.resize(nt);
  auto for_cells = [&](std::size_t t, auto&& f) {
    const auto& tri = mesh_.triangles[t];
    const auto &a = mesh_.vertices[tri[0]], &b = mesh_.vertices[tri[1]], &c = mesh_.vertices[tri[2]];
    const int x0 = cell_x(std::min({a.x(), b.x(), c.x()})), x1 = cell_x(std::max({a.x(), b.x(), c.x()}));
    const int y0 = cell_y(std::min({a.y(), b.y(), c.y()})), y1 = cell_y(std::max({a.y(), b.y(), c.y()}));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) f(static_cast<std::size_t>(y) * gx_ + x);
  };
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh_.triangles[t];
    tri_zmax_[t] = std::max({mesh_.vertices[tri[0]].z(), mesh_.vertices[tri[1]].z(), mesh_.vertices[tri[2]].z()});
    for_cells(t, [&](std::size_t c) { ++count[c + 1]; });
  }
  for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
  cell_start_ = count;
  cell_tris_.resize(count.back());
  for (std::size_t t = 0; t < nt; ++t)
    for_cells(t, [&](std::size_t c) { cell_tris_[count[c]++] = static_cast<std::uint32_t>(t); });
}

int MeshShape::cell_x(double x) const {
  return std::clamp(static_cast<int>(std::floor((x - box_.lo.x()) * inv_hx_)), 0, gx_ - 1);
}
int MeshShape::cell_y(double y) const {
  return std::clamp(static_cast<int>(std::floor((y - box_.lo.y()) * inv_hy_)), 0, gy_ - 1);
}

int MeshShape::winding_number(const Eigen::Vector3d& p) const {
  if ((p - box_.lo).minCoeff() < 0.0 || (box_.hi - p).minCoeff() < 0.0) return 0;
  const std::size_t c = static_cast<std::size_t>(cell_y(p.y())) * gx_ + cell_x(p.x());
  int w = 0;
  for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
    const std::uint32_t t = cell_tris_[k];
    if (tri_zmax_[t] < p.z()) continue;
    const auto& tri = mesh_.triangles[t];
    const auto &a = mesh_.vertices[tri[0]], &b = mesh_.vertices[tri[1]], &cc = mesh_.vertices[tri[2]];
    const int wt = crossing(a, b, p) + crossing(b, cc, p) + crossing(cc, a, p);
    if (wt == 0) continue;
    const Eigen::Vector3d n = (b - a).cross(cc - a);
    if (n.z() == 0.0) continue;
    const double z_hit = a.z() - (n.x() * (p.x() - a.x()) + n.y() * (p.y() - a.y())) / n.z();
    if (z_hit > p.z()) w += wt;
  }
  return w;
}

bool MeshShape::contains(const Eigen::Vector3d& p) const { return winding_number(p) != 0; }

std::string MeshShape::describe() const {
  std::ostringstream s;
  s << "triangle mesh of " << mesh_.triangles.size() << " triangles, volume " << volume_;
  return s.str();
}

}  // namespace bpmcal::engine
