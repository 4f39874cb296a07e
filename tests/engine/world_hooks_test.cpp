// The hooks a bond model uses: an extra stage, a widened pair search, an extra time-step bound.
#include <catch2/catch.hpp>

#include "engine/world.hpp"

using namespace bpmcal::engine;

TEST_CASE("an added stage runs after contacts every step and its forces act", "[world][hooks]") {
  World w;
  w.params.gravity = Vec3::Zero();
  w.spheres.add(Vec3::Zero(), 1e-3, 2630.0, 0, 1);
  const double force = 1e-3;  // (N) along x, from the 'bonds' stage
  int calls = 0;
  w.add_stage("contacts", Stage{"bonds", [&](World& ww) {
                                  ++calls;
                                  ww.spheres.f[0].x() += force;
                                }, 0.0, true});
  std::vector<std::string> names;
  for (const Stage& s : w.stages) names.push_back(s.name);
  CHECK(names == std::vector<std::string>{"predict", "neighbours", "contacts", "bonds", "walls",
                                          "integrate", "record"});
  w.params.dt = 1e-6;
  REQUIRE(w.initialise().ok);
  CHECK(calls == 1);  // in_initial_forces: part of the t = 0 forces
  REQUIRE(w.advance(1000).ok);
  CHECK(calls == 1001);
  // Constant force from rest: x = F t^2 / (2 m), exact for velocity Verlet.
  const double t = w.time, m = w.spheres.mass[0];
  CHECK(w.spheres.x[0].x() == Approx(force * t * t / (2.0 * m)).epsilon(1e-9));
  CHECK(w.find_stage("bonds")->seconds > 0.0);
}

TEST_CASE("pair search with a contact radius above the physical one", "[neighbours][hooks]") {
  Spheres s;
  s.add(Vec3(0, 0, 0), 1e-3, 2630.0, 0, 1);
  s.add(Vec3(2.04e-3, 0, 0), 1e-3, 2630.0, 0, 2);   // gap 2 % of the radius sum
  s.add(Vec3(0, 2.10e-3, 0), 1e-3, 2630.0, 0, 3);   // gap 5 %
  s.add(Vec3(0, 0, -1.9e-3), 1e-3, 2630.0, 0, 4);   // overlapping
  const PairIndexList touching = pairs_within(s, 1.0);
  REQUIRE(touching.size() == 1);
  CHECK((touching.i[0] == 0 && touching.j[0] == 3));
  const PairIndexList near = pairs_within(s, 1.03);
  REQUIRE(near.size() == 2);
  CHECK((near.i[0] == 0 && near.j[0] == 1));
  CHECK((near.i[1] == 0 && near.j[1] == 3));
  // The Verlet list widens the same way.
  World w;
  w.spheres = s;
  w.params.gravity = Vec3::Zero();
  w.params.search_radius_factor = 1.06;
  w.params.skin = 1e-9;
  REQUIRE(w.initialise().ok);
  CHECK(w.pairs.size() == 3);  // 0-1, 0-2, 0-3 (the others are more than 6 % apart)
  CHECK(w.contact_count == 1);  // only 0-3 touches: the widened list does not widen the law
}

TEST_CASE("the step's stage order is fixed: force stages only between contacts and walls", "[world][hooks]") {
  World w;
  CHECK(stage_order_error(w.stages).empty());
  const auto noop = [](World&) {};
  // A stage asked to follow a stage that does not exist is a force stage: it goes before walls.
  w.add_stage("no such stage", Stage{"extra", noop, 0.0, false});
  std::vector<std::string> names;
  for (const Stage& s : w.stages) names.push_back(s.name);
  CHECK(names == std::vector<std::string>{"predict", "neighbours", "contacts", "extra", "walls", "integrate",
                                          "record"});
  CHECK(stage_order_error(w.stages).empty());
  // Any other place is named.
  World late;
  late.add_stage("integrate", Stage{"late", noop, 0.0, false});
  CHECK(stage_order_error(late.stages) == "stage 'late' runs outside contacts .. walls, where force stages belong");
  World swapped;
  std::swap(swapped.stages[3], swapped.stages[4]);  // integrate before walls
  CHECK(stage_order_error(swapped.stages) == "stage 'integrate' out of order: expected 'walls'");
  World missing;
  missing.stages.pop_back();
  CHECK(stage_order_error(missing.stages) == "stage 'record' is missing");
  World twice;
  twice.stages.push_back(twice.stages.back());
  CHECK(stage_order_error(twice.stages) == "stage 'record' appears twice");
}
