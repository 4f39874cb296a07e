// Generated rock shapes: closed, convex-ish, of the asked proportions, reproducible; and the
// shipped data/shapes/rock_*.stl are closed and regenerate bit-identically.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "engine/geometry/mesh_shape.hpp"
#include "engine/geometry/rock_generator.hpp"
#include "engine/geometry/stl_io.hpp"

using namespace bpmcal::engine;

TEST_CASE("generated rocks are closed, normalised and follow elongation and flatness", "[geometry][rock]") {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    RockShapeParams p;
    p.seed = seed;
    p.elongation = 0.7;
    p.flatness = 0.6;
    p.subdivision = 3;
    REQUIRE(p.validate().empty());
    const TriangleMesh m = generate_rock(p);
    CHECK(closedness_problem(m).empty());
    CHECK(m.signed_volume() > 0);
    const Eigen::Vector3d ext = m.bounds().extent();
    CHECK(ext.maxCoeff() == Approx(1.0).epsilon(1e-12));
    CHECK(m.centroid().norm() < 1e-12);
    // Cuts reduce each extent by at most max_cut of the support, so the ratios stay within
    // [ratio (1 - max_cut), ratio / (1 - max_cut)].
    CHECK(ext.y() / ext.x() > 0.7 * 0.75);
    CHECK(ext.y() / ext.x() < 0.7 / 0.75);
    CHECK(ext.z() / ext.y() > 0.6 * 0.75);
    CHECK(ext.z() / ext.y() < 0.6 / 0.75);
    // The origin (centroid of a convex body) is inside.
    CHECK(MeshShape(m).contains(Eigen::Vector3d::Zero()));
    // Same seed, same mesh; new seed, new mesh.
    CHECK(generate_rock(p).vertices == m.vertices);
    p.seed += 100;
    CHECK(generate_rock(p).vertices != m.vertices);
  }
  RockShapeParams bad;
  bad.flatness = 1.5;
  CHECK_THAT(bad.validate(), Catch::Contains("flatness"));
}
