// The non-adhesive option of the Hertz-Mindlin contact: the wall never pulls a rebounding sphere.
#include <catch2/catch.hpp>
#include <algorithm>

#include "engine/world.hpp"

using namespace bpmcal::engine;

namespace {

// A sphere thrown at a floor at 1 m/s with low restitution; the lowest wall force over the
// impact (positive = pushing the sphere up) and the rebound speed.
std::pair<double, double> impact(bool no_tension) {
  World w;
  w.materials.clear();
  Interaction in{0.0, 0.2, 0.0};
  in.no_tension = no_tension;
  w.materials.add(Material::rock(), in);
  const double r = 1e-3;
  w.walls.push_back(Wall::infinite_plane(Vec3::Zero(), Vec3::UnitZ()));
  w.walls.back().material = 0;
  w.spheres.add(Vec3(0, 0, r * 1.0001), r, 2630.0, 0, 1);
  w.spheres.v[0] = Vec3(0, 0, -1.0);
  w.params.gravity = Vec3::Zero();
  w.params.dt = 0.02 * w.rayleigh_time_step();
  REQUIRE(w.initialise().ok);
  double lowest = 0.0;
  for (int k = 0; k < 20000; ++k) {
    REQUIRE(w.advance(1).ok);
    lowest = std::min(lowest, -w.walls[0].force.z());
  }
  return {lowest, w.spheres.v[0].z()};
}

}  // namespace

TEST_CASE("with no_tension the wall force stays compressive where Eq. 3 damping pulls", "[contact]") {
  const auto [pull, v_free] = impact(false);
  const auto [none, v_clamped] = impact(true);
  // Eq. 3 as is: at the end of the impact the damping term exceeds the vanishing elastic force
  // (Hertz damping scales as dn^(1/4), the spring as dn^(3/2)), so the wall pulls.
  CHECK(pull < 0.0);
  CHECK(none >= 0.0);
  // Both rebound; without the pull the sphere leaves a little faster (less is taken back).
  CHECK(v_free > 0.0);
  CHECK(v_clamped >= v_free);
}
