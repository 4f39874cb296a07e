#pragma once
// A closed triangle mesh as a selection space, with a point-in-mesh test that is exact in its
// topology and fast for thousands of queries.
//
// Inside test: the winding number of the surface around p, counted along the ray from p in +z.
// Each triangle's contribution is the 2D winding number of its (x, y) projection around p,
// summed edge by edge with Sunday's half-open crossing rule (Sunday 2001, "Inclusion of a point
// in a polygon"), and it counts only when the triangle's plane is hit above p. The edge test
// computes the orientation with the edge's endpoints in a canonical (lexicographic) order, so a
// shared edge gives exactly opposite answers in its two triangles: a ray through an edge or a
// vertex is counted exactly once, never twice or not at all, and no random rays or votes are
// needed. Only points within rounding distance of the surface can go either way.
//
// Acceleration: a 2D grid over the mesh's (x, y) bounds; each triangle is listed in the cells
// its projected bounding box touches, so a query visits only the triangles of its own cell.
#include <vector>

#include "engine/geometry/shape.hpp"
#include "engine/geometry/triangle_mesh.hpp"

namespace bpmcal::engine {

class MeshShape final : public Shape {
public:
  // `mesh` must be closed (closedness_problem(mesh) empty); orientation may be either way.
  explicit MeshShape(TriangleMesh mesh);
  bool contains(const Eigen::Vector3d& p) const override;
  double volume() const override { return volume_; }
  Aabb bounds() const override { return box_; }
  std::string describe() const override;
  const TriangleMesh& mesh() const { return mesh_; }
  // Winding number of the surface around p (+-1 inside, 0 outside for a closed mesh).
  int winding_number(const Eigen::Vector3d& p) const;

private:
  TriangleMesh mesh_;
  Aabb box_;
  double volume_ = 0.0;
  int gx_ = 1, gy_ = 1;
  double inv_hx_ = 1.0, inv_hy_ = 1.0;
  std::vector<std::uint32_t> cell_start_;  // CSR lists of triangle ids per cell
  std::vector<std::uint32_t> cell_tris_;
  std::vector<double> tri_zmax_;
  int cell_x(double x) const;
  int cell_y(double y) const;
};

}  // namespace bpmcal::engine
