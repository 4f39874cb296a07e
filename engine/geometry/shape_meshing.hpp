#pragma once
// Closed triangle meshes of the analytic shapes (outward, counter-clockwise), used to export a
// selection space as STL and to test the point-in-mesh code against analytic inside tests.
#include "engine/geometry/triangle_mesh.hpp"

namespace bpmcal::engine {

// Unit icosphere: the icosahedron with each triangle split into 4, `level` times, vertices
// pushed onto the unit sphere (20 * 4^level triangles). Vertices lie on the sphere, faces inside.
TriangleMesh icosphere(int level);
TriangleMesh sphere_mesh(double radius, int level);
TriangleMesh ellipsoid_mesh(const Eigen::Vector3d& semi_axes, int level);
// Box with each face split into n x n squares (two triangles each).
TriangleMesh box_mesh(const Eigen::Vector3d& half_extents, int n = 1);
// Cylinder about z, from -h/2 to h/2: `segments` side quads, caps as fans around their centre.
// The polygon is inscribed (vertices on the circle).
TriangleMesh cylinder_mesh(double radius, double height, int segments);

}  // namespace bpmcal::engine
