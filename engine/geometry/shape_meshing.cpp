#include "engine/geometry/shape_meshing.hpp"

#include <cmath>
#include <map>
#include <numbers>

namespace bpmcal::engine {

TriangleMesh icosphere(int level) {
  TriangleMesh m;
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const double base[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                              {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (const auto& v : base) m.vertices.push_back(Eigen::Vector3d(v[0], v[1], v[2]).normalized());
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
      const auto id = static_cast<std::uint32_t>(m.vertices.size() - 1);
      mid.emplace(key, id);
      return id;
    };
    std::vector<std::array<std::uint32_t, 3>> next;
    next.reserve(4 * m.triangles.size());
    for (const auto& tri : m.triangles) {
      const auto ab = midpoint(tri[0], tri[1]), bc = midpoint(tri[1], tri[2]), ca = midpoint(tri[2], tri[0]);
      next.push_back({tri[0], ab, ca});
      next.push_back({tri[1], bc, ab});
      next.push_back({tri[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    m.triangles = std::move(next);
  }
  return m;
}

TriangleMesh sphere_mesh(double radius, int level) {
  TriangleMesh m = icosphere(level);
  for (auto& v : m.vertices) v *= radius;
  return m;
}

TriangleMesh ellipsoid_mesh(const Eigen::Vector3d& semi_axes, int level) {
  TriangleMesh m = icosphere(level);
  for (auto& v : m.vertices) v = v.cwiseProduct(semi_axes);
  return m;
}

TriangleMesh box_mesh(const Eigen::Vector3d& h, int n) {
  TriangleMesh m;
  std::map<std::array<int, 3>, std::uint32_t> index;  // lattice point -> vertex
  auto vertex = [&](std::array<int, 3> q) {
    auto [it, inserted] = index.try_emplace(q, static_cast<std::uint32_t>(m.vertices.size()));
    if (inserted) {
      Eigen::Vector3d p;
      for (int d = 0; d < 3; ++d) p[d] = h[d] * (2.0 * q[d] / n - 1.0);
      m.vertices.push_back(p);
    }
    return it->second;
  };
  // Each face: fixed axis `a` at side s (0 or n), spanned by axes u, v chosen so that u x v
  // points outward.
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      int u = (a + 1) % 3, v = (a + 2) % 3;
      if (side == 0) std::swap(u, v);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          auto q = [&](int di, int dj) {
            std::array<int, 3> p{};
            p[a] = side * n;
            p[u] = i + di;
            p[v] = j + dj;
            return vertex(p);
          };
          const auto p00 = q(0, 0), p10 = q(1, 0), p11 = q(1, 1), p01 = q(0, 1);
          m.triangles.push_back({p00, p10, p11});
          m.triangles.push_back({p00, p11, p01});
        }
    }
  return m;
}

TriangleMesh cylinder_mesh(double radius, double height, int segments) {
  TriangleMesh m;
  const double z0 = -0.5 * height, z1 = 0.5 * height;
  m.vertices.emplace_back(0.0, 0.0, z0);
  m.vertices.emplace_back(0.0, 0.0, z1);
  for (int k = 0; k < segments; ++k) {
    const double phi = 2.0 * std::numbers::pi * k / segments;
    m.vertices.emplace_back(radius * std::cos(phi), radius * std::sin(phi), z0);
    m.vertices.emplace_back(radius * std::cos(phi), radius * std::sin(phi), z1);
  }
  for (int k = 0; k < segments; ++k) {
    const auto b0 = static_cast<std::uint32_t>(2 + 2 * k), t0 = b0 + 1;
    const auto b1 = static_cast<std::uint32_t>(2 + 2 * ((k + 1) % segments)), t1 = b1 + 1;
    m.triangles.push_back({b0, b1, t1});  // side, outward
    m.triangles.push_back({b0, t1, t0});
    m.triangles.push_back({0, b1, b0});  // bottom cap faces -z
    m.triangles.push_back({1, t0, t1});  // top cap faces +z
  }
  return m;
}

}  // namespace bpmcal::engine
