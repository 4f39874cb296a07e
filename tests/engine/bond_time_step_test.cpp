// The bond time-step limit against closed forms for one bonded pair.
#include "engine/bond_model.hpp"
#include "engine/bond_time_step.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace bpmcal::engine;

namespace {

// Two equal rock spheres of radius r touching along x, joined by one bond of radius rb.
struct BondedPair {
  Spheres s;
  Bonds b;
};

BondedPair bonded_pair(double r, double rb) {
  BondedPair p;
  p.s.add(Vec3(-r, 0, 0), r, 2630.0, 0, 0);
  p.s.add(Vec3(r, 0, 0), r, 2630.0, 0, 1);
  p.b.add(p.s, 0, 1, rb, 36e6, 24e6);
  p.b.rebuild_adjacency(2);
  return p;
}

}  // namespace

TEST_CASE("bond time step: one bonded pair, translational and rotational limits", "[bond_time_step]") {
  const double r = 1e-3, rb = 0.5e-3;
  auto [s, b] = bonded_pair(r, rb);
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

TEST_CASE("bond modal time step: one bonded pair against its closed-form modes", "[bond_time_step]") {
  // Two equal touching spheres along x. The pair's modes (relative motion; the rigid ones have
  // omega 0): axial 2 kn A / m; shear with rotation (u_j = -u_i = u y, th_i = th_j = th z) from
  // E = 2 ks A (u - r th)^2: omega^2 = 2 ks A (1/m + r^2/I_s); bending 2 kn I / I_s; twist
  // 2 ks J / I_s. Velocity Verlet's limit is 2 / the largest omega.
  const double r = 1e-3;
  for (double rb : {0.5e-3, 1e-3}) {
    for (double ks : {667e9, 100e9, 1670e9}) {
      const auto [p2, b] = bonded_pair(r, rb);
      BondParams p;
      p.ks = ks;
      const BondSection sec = bond_section(rb);
      const double m = p2.mass[0], is = p2.inertia[0];
      const double w2 = std::max({2.0 * p.kn * sec.area / m, 2.0 * p.ks * sec.area * (1.0 / m + r * r / is),
                                  2.0 * p.kn * sec.inertia / is, 2.0 * p.ks * sec.polar / is});
      const BondModalStep ms = bond_modal_time_step(p2, b, p);
      CHECK(ms.omega_max == Approx(std::sqrt(w2)).epsilon(1e-9));
      CHECK(ms.dt == Approx(2.0 / std::sqrt(w2)).epsilon(1e-9));
      UNSCOPED_INFO("rb " << rb << " ks " << ks << ": sqrt(2) dt_s / modal limit "
                    << std::sqrt(2.0) * bond_time_step(p2, b, p).dt / ms.dt);
    }
  }
  // no intact bond: no limit
  auto [p2, b] = bonded_pair(r, 0.5e-3);
  b.intact[0] = 0;
  CHECK(std::isinf(bond_modal_time_step(p2, b, BondParams{}).dt));
}

TEST_CASE("bond modal time step: separate bodies, the stiffest one sets the limit", "[bond_time_step]") {
  // Two bonded pairs far apart (two bodies, as the rocks of a bed) with different bond radii,
  // plus a lone sphere: the limit is the smaller of the pairs' own limits, whatever the order.
  const double r = 1e-3;
  const auto [a, ba] = bonded_pair(r, 0.5e-3);
  const auto [b, bb] = bonded_pair(r, 1e-3);
  const BondParams p;
  const double dt_a = bond_modal_time_step(a, ba, p).dt, dt_b = bond_modal_time_step(b, bb, p).dt;
  REQUIRE(dt_b < 0.9 * dt_a);  // the wider bond is the stiffer
  Spheres s;
  Bonds bonds;
  s.add(Vec3(0.1, 0, 0), r, 2630.0, 0, 0);  // unbonded
  for (int body = 0; body < 2; ++body) {
    const double off = 0.05 * body;
    const auto first = static_cast<std::uint32_t>(s.size());
    s.add(Vec3(-r, off, 0), r, 2630.0, 0, first);
    s.add(Vec3(r, off, 0), r, 2630.0, 0, first + 1);
    bonds.add(s, first, first + 1, body == 0 ? 1e-3 : 0.5e-3, 36e6, 24e6);
  }
  bonds.rebuild_adjacency(s.size());
  const BondModalStep both = bond_modal_time_step(s, bonds, p);
  CHECK(both.dt == Approx(std::min(dt_a, dt_b)).epsilon(1e-9));
  // a broken bond takes its body out: the softer pair is left
  bonds.intact[0] = 0;
  CHECK(bond_modal_time_step(s, bonds, p).dt == Approx(dt_a).epsilon(1e-9));
}
