#include "engine/geometry/triangle_mesh.hpp"

#include <algorithm>
#include <map>
#include <sstream>
#include <unordered_map>

namespace bpmcal::engine {

double TriangleMesh::signed_volume() const {
  double v = 0.0;
  for (const auto& t : triangles) v += vertices[t[0]].dot(vertices[t[1]].cross(vertices[t[2]]));
  return v / 6.0;
}

Eigen::Vector3d TriangleMesh::centroid() const {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  double v = 0.0;
  for (const auto& t : triangles) {
    const auto &a = vertices[t[0]], &b = vertices[t[1]], &c = vertices[t[2]];
    const double vt = a.dot(b.cross(c)) / 6.0;  // tetrahedron (0, a, b, c)
    v += vt;
    m += vt * (a + b + c) / 4.0;
  }
  return m / v;
}

double TriangleMesh::surface_area() const {
  double s = 0.0;
  for (const auto& t : triangles)
    s += 0.5 * (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]).norm();
  return s;
}

Aabb TriangleMesh::bounds() const {
  Aabb b;
  if (vertices.empty()) return b;
  b.lo = b.hi = vertices[0];
  for (const auto& v : vertices) {
    b.lo = b.lo.cwiseMin(v);
    b.hi = b.hi.cwiseMax(v);
  }
  return b;
}

void TriangleMesh::flip_orientation() {
  for (auto& t : triangles) std::swap(t[1], t[2]);
}

void TriangleMesh::transform(const Eigen::Matrix3d& linear, const Eigen::Vector3d& shift) {
  for (auto& v : vertices) v = linear * v + shift;
  if (linear.determinant() < 0.0) flip_orientation();
}

namespace {
struct PointKey {
  double x, y, z;
  bool operator==(const PointKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct PointHash {
  std::size_t operator()(const PointKey& k) const {
    const std::hash<double> h;
    std::size_t s = h(k.x);
    s ^= h(k.y) + 0x9e3779b97f4a7c15ULL + (s << 6) + (s >> 2);
    s ^= h(k.z) + 0x9e3779b97f4a7c15ULL + (s << 6) + (s >> 2);
    return s;
  }
};
}  // namespace

TriangleMesh weld(const std::vector<Eigen::Vector3d>& soup) {
  TriangleMesh m;
  std::unordered_map<PointKey, std::uint32_t, PointHash> index;
  auto id = [&](const Eigen::Vector3d& p) {
    const PointKey k{p.x() + 0.0, p.y() + 0.0, p.z() + 0.0};  // + 0.0 folds -0 into +0
    auto [it, inserted] = index.try_emplace(k, static_cast<std::uint32_t>(m.vertices.size()));
    if (inserted) m.vertices.push_back(p);
    return it->second;
  };
  for (std::size_t i = 0; i + 2 < soup.size(); i += 3)
    m.triangles.push_back({id(soup[i]), id(soup[i + 1]), id(soup[i + 2])});
  return m;
}

std::string closedness_problem(const TriangleMesh& mesh) {
  if (mesh.triangles.size() < 4) {
    return "mesh is not closed: " + std::to_string(mesh.triangles.size()) +
           " triangle(s), a closed surface needs at least 4";
  }
  std::ostringstream out;
  auto at = [&](std::uint32_t v) {
    std::ostringstream s;
    const auto& p = mesh.vertices[v];
    s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
    return s.str();
  };
  std::size_t degenerate = 0;
  std::size_t first_degenerate = 0;
  // Directed edge (a, b) -> count; a closed oriented manifold has each directed edge once and
  // its reverse once.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
      if (degenerate++ == 0) first_degenerate = t;
      continue;
    }
    for (int k = 0; k < 3; ++k) ++directed[{tri[k], tri[(k + 1) % 3]}];
  }
  if (degenerate > 0) {
    out << "mesh has " << degenerate << " degenerate triangle(s) with a repeated vertex, the first is triangle "
        << first_degenerate + 1 << " at " << at(mesh.triangles[first_degenerate][0]);
    return out.str();
  }
  std::size_t open = 0, nonmanifold = 0, flipped = 0;
  std::string first_open, first_nonmanifold, first_flipped;
  for (const auto& [e, n] : directed) {
    const auto rev = directed.find({e.second, e.first});
    const int m = rev == directed.end() ? 0 : rev->second;
    const std::string where = "edge " + at(e.first) + "-" + at(e.second);
    if (n + m == 1) {
      if (open++ == 0) first_open = where;
    } else if (n + m > 2) {
      if (e.first < e.second && nonmanifold++ == 0)
        first_nonmanifold = where + " is shared by " + std::to_string(n + m) + " triangles";
    } else if (n == 2) {
      if (flipped++ == 0) first_flipped = where;
    }
  }
  if (open > 0) {
    out << "mesh is not closed: " << open << " open edge(s) used by only one triangle, the first is " << first_open;
  } else if (nonmanifold > 0) {
    out << "mesh is not edge-manifold: " << nonmanifold << " edge(s) shared by more than two triangles; "
        << first_nonmanifold;
  } else if (flipped > 0) {
    out << "mesh is not consistently oriented: " << flipped << " edge(s) traversed twice in the same direction, the first is "
        << first_flipped;
  }
  return out.str();
}

}  // namespace bpmcal::engine
