// Walls: geometry, prescribed motion, measured force.
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/world.hpp"

using namespace bpmcal::engine;

TEST_CASE("wall motion programmes: displacement and velocity in closed form", "[wall]") {
  WallMotion m;
  m.kind = WallMotion::Kind::velocity_program;
  m.times = {0.0, 1.0, 3.0};
  m.values = {Vec3(0, 0, 0), Vec3(0, 0, -2.0), Vec3(0, 0, -2.0)};
  CHECK(m.velocity_at(0.5).z() == Approx(-1.0));
  CHECK(m.displacement(1.0).z() == Approx(-1.0));            // area of the ramp
  CHECK(m.displacement(2.0).z() == Approx(-3.0));            // then constant -2 m/s
  CHECK(m.displacement(4.0).z() == Approx(-7.0));            // keeps the last velocity
  WallMotion d;
  d.kind = WallMotion::Kind::displacement_program;
  d.times = {0.0, 2.0};
  d.values = {Vec3::Zero(), Vec3(0.4, 0, 0)};
  CHECK(d.displacement(1.0).x() == Approx(0.2));
  CHECK(d.velocity_at(1.0).x() == Approx(0.2));
  CHECK(d.displacement(5.0).x() == Approx(0.4));
  CHECK(d.velocity_at(5.0).x() == 0.0);
}

TEST_CASE("wall proximity: rectangle edges, cylinder side and caps", "[wall]") {
  const Wall rect = Wall::rectangle(Vec3::Zero(), Vec3::UnitZ(), Vec3::UnitX(), 1.0, 0.5);
  auto p = wall_proximity(rect, 0, Vec3(0.2, 0.1, 0.3));
  CHECK(p.gap == Approx(0.3));
  p = wall_proximity(rect, 0, Vec3(1.3, 0.0, 0.4));  // beyond the edge: distance to the edge
  CHECK(p.gap == Approx(0.5));
  CHECK(p.n.x() == Approx(0.6));
  const Wall cyl = Wall::cylinder_inner(Vec3::Zero(), Vec3::UnitZ(), 0.06, 0.2, true, true);
  CHECK(wall_patch_count(cyl) == 3);
  p = wall_proximity(cyl, 0, Vec3(0.05, 0, 0.1));
  CHECK(p.gap == Approx(0.01));
  CHECK(p.n.x() == Approx(-1.0));
  p = wall_proximity(cyl, 1, Vec3(0.05, 0, 0.002));
  CHECK(p.gap == Approx(0.002));
  p = wall_proximity(cyl, 2, Vec3(0.0, 0, 0.19));
  CHECK(p.gap == Approx(0.01));
  CHECK(p.n.z() == Approx(-1.0));
}

TEST_CASE("a sphere at rest in a capped cylinder corner is held by floor and side", "[wall]") {
  World w;
  w.materials.clear();
  w.materials.add(Material::rock(), Interaction{0.5, 0.5, 0.0});
  const double R = 0.01, r = 1e-3;
  w.walls.push_back(Wall::cylinder_inner(Vec3::Zero(), Vec3::UnitZ(), R, 0.05, true, false));
  w.walls.back().material = 0;
  // Pressed into the corner: gravity down, a sideways push of 1x its weight.
  w.spheres.add(Vec3(R - r, 0, r), r, 2630.0, 0, 1);
  w.params.gravity = Vec3(9.81, 0, -9.81);
  w.params.dt = 0.2 * w.rayleigh_time_step();
  REQUIRE(w.initialise().ok);
  REQUIRE(w.advance(40000).ok);
  const double weight = w.spheres.mass[0] * 9.81;
  CHECK(w.walls[0].force.z() == Approx(-weight).epsilon(1e-3));
  CHECK(w.walls[0].force.x() == Approx(weight).epsilon(1e-3));
  CHECK(w.spheres.v[0].norm() < 1e-5);
}

TEST_CASE("a wall moving at constant speed does the work it should on a sphere it pushes", "[wall][energy]") {
  World w;
  w.materials.clear();
  w.materials.add(Material::rock(), Interaction{0.0, 0.9, 0.0});
  w.params.gravity = Vec3::Zero();
  Wall plate = Wall::infinite_plane(Vec3(-2e-3, 0, 0), Vec3::UnitX());
  plate.material = 0;
  plate.motion.kind = WallMotion::Kind::constant_velocity;
  plate.motion.velocity = Vec3(0.5, 0, 0);
  w.walls.push_back(plate);
  w.spheres.add(Vec3::Zero(), 1e-3, 2630.0, 0, 1);
  w.params.dt = 0.1 * w.rayleigh_time_step();
  REQUIRE(w.initialise().ok);
  const double e0 = w.energy.total();
  while (w.time < 0.01) REQUIRE(w.step().ok);
  // The sphere leaves faster than the plate: v = (1 + e) 0.5 m/s for a massive plate.
  CHECK(w.spheres.v[0].x() == Approx(1.9 * 0.5).epsilon(0.02));
  CHECK(w.walls[0].displacement.x() == Approx(0.5 * w.time));
  // Work by the wall = kinetic energy gained + damping loss: the account closes.
  CHECK(w.energy.wall_work > 0.0);
  CHECK(w.energy.total() == Approx(e0).margin(1e-3 * w.energy.wall_work));
}
