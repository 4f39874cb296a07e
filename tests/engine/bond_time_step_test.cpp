// The bond time-step limit against closed forms for one bonded pair.
#include "engine/bond_model.hpp"
#include "engine/bond_time_step.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace bpmcal::engine;

TEST_CASE("bond time step: one bonded pair, translational and rotational limits", "[bond_time_step]") {
  Spheres s;
  const double r = 1e-3, rb = 0.5e-3;
  s.add(Vec3(-r, 0, 0), r, 2630.0, 0, 0);
  s.add(Vec3(r, 0, 0), r, 2630.0, 0, 1);
  Bonds b;
  b.add(s, 0, 1, rb, 36e6, 24e6);
  b.rebuild_adjacency(2);
  BondParams p;
  const BondSection sec = bond_section(rb);
  const double dt_t = std::sqrt(s.mass[0] / ((p.kn + p.ks) * sec.area));
  const double dt_r = std::sqrt(s.inertia[0] / (p.kn * sec.inertia + p.ks * sec.polar + p.ks * sec.area * r * r));
  const BondTimeStep ts = bond_time_step(s, b, p);
  CHECK(ts.dt == Approx(std::min(dt_t, dt_r)));
  CHECK(ts.rotational == (dt_r < dt_t));
  // the axial two-body mode has omega^2 = 2 kn A / m; velocity Verlet is stable below 2/omega:
  // the World's estimate sqrt(2) dt_s stays below it
  const double critical_axial = 2.0 / std::sqrt(2.0 * p.kn * sec.area / s.mass[0]);
  CHECK(std::sqrt(2.0) * ts.dt < critical_axial);
  // damping shrinks the step by sqrt(1 + z^2) - z
  p.damping_ratio = 0.5;
  CHECK(bond_time_step(s, b, p).dt == Approx(ts.dt * (std::sqrt(1.25) - 0.5)));
  // a broken bond no longer limits the step; a fixed sphere never does
  b.intact[0] = 0;
  CHECK(std::isinf(bond_time_step(s, b, p).dt));
}

TEST_CASE("bond time step: combined with the Rayleigh step", "[bond_time_step]") {
  BondTimeStep bond;
  bond.dt = 3e-7;
  CHECK(combined_time_step(4e-6, 0.2, bond) == 3e-7);
  CHECK(combined_time_step(1e-6, 0.2, bond) == Approx(2e-7));
  CHECK(combined_time_step(1e-6, 0.2, BondTimeStep{}) == Approx(2e-7));
}

TEST_CASE("bond time step: the World refuses a step above the bond limit", "[bond_time_step]") {
  World w;
  w.params.gravity = Vec3::Zero();
  w.spheres.add(Vec3(-1e-3, 0, 0), 1e-3, 2630.0, 0, 0);
  w.spheres.add(Vec3(1e-3, 0, 0), 1e-3, 2630.0, 0, 1);
  auto model = install_bonds(w, BondFormationParams{}, BondParams{});
  const double limit = bond_critical_step(w.spheres, *model);
  REQUIRE(limit < w.rayleigh_time_step());
  CHECK(w.critical_time_step() == Approx(limit));
  w.params.dt = 1.01 * limit;
  const StepStatus st = w.initialise();
  CHECK_FALSE(st.ok);
  CHECK(st.message.find("bond") != std::string::npos);
  w.params.dt = 0.0;
  REQUIRE(w.initialise().ok);
  CHECK(w.dt == Approx(0.2 * limit));
}
