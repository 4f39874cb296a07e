#pragma once
// An indexed triangle mesh (shared vertices), the form in which closedness can be checked and
// inside tests are exact per edge. STL files are triangle soups; stl_io.hpp welds them into
// this form by exact coordinate match.
#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/geometry/shape.hpp"

namespace bpmcal::engine {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise seen from outside

  // Signed enclosed volume by the divergence theorem: sum over triangles of a . (b x c) / 6.
  // Positive for outward-facing (counter-clockwise) triangles of a closed mesh.
  double signed_volume() const;
  // Volume centroid (same theorem, first moments of the tetrahedra from the origin).
  Eigen::Vector3d centroid() const;
  double surface_area() const;
  Aabb bounds() const;
  void flip_orientation();
  void transform(const Eigen::Matrix3d& linear, const Eigen::Vector3d& shift);
};

// Welds a triangle soup (3 points per triangle) by exact coordinate equality.
TriangleMesh weld(const std::vector<Eigen::Vector3d>& soup);

// Closedness check: every edge must be used by exactly two triangles, in opposite directions
// (a watertight, edge-manifold, consistently oriented surface), and no triangle may repeat a
// vertex. Returns an empty string when closed, else one line naming the first problem found,
// its location and the count of such problems.
std::string closedness_problem(const TriangleMesh& mesh);

}  // namespace bpmcal::engine
