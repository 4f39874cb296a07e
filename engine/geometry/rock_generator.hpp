#pragma once
// Seeded irregular rock shapes, standing in for the five 3D-scanned rocks of thesis 3.2.1 vii
// that we do not have. A rock is a convex body: an ellipsoid with semi-axes 1, elongation,
// elongation * flatness (long, intermediate, short along x, y, z: Zingg's b/a and c/b ratios)
// cut by `facets` random planes, each at a random depth below the ellipsoid's support in its
// direction, so that the surface shows flat fracture faces meeting in edges. It is meshed by
// moving each vertex of an icosphere radially onto the body's surface (r(u) = min over the
// ellipsoid and the planes of the distance along u); a radial map of a sphere mesh of a
// star-shaped body is closed and free of self-intersections by construction. Finally the mesh
// is moved so that its volume centroid is at the origin and scaled so that its longest
// bounding-box extent is 1.
#include <cstdint>
#include <string>

#include "engine/geometry/triangle_mesh.hpp"

namespace bpmcal::engine {

struct RockShapeParams {
  double elongation = 0.75;  // intermediate / long axis (-), (0, 1]
  double flatness = 0.7;     // short / intermediate axis (-), (0, 1]
  int facets = 14;           // number of cutting planes (-)
  double max_cut = 0.25;     // deepest cut as a fraction of the support distance (-), [0, 0.9]
  int subdivision = 4;       // icosphere level: 20 * 4^level triangles (-)
  std::uint64_t seed = 1;

  std::string validate() const;  // empty when valid
};

TriangleMesh generate_rock(const RockShapeParams& params);

}  // namespace bpmcal::engine
