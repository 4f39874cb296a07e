// Normal and oblique impacts against closed-form contact mechanics.
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/world.hpp"

using namespace bpmcal::engine;

namespace {

constexpr double pi = 3.14159265358979323846;

// A World with one material of given restitution and friction, no gravity.
World make_world(double restitution, double friction, double rolling = 0.0) {
  World w;
  w.materials.clear();
  Material rock = Material::rock();
  w.materials.add(rock, Interaction{friction, restitution, rolling});
  w.params.gravity = Vec3::Zero();
  return w;
}

// Hertz (1882) for a frictionless elastic impact at relative approach speed v: maximum overlap
// (5 m* v^2 / (4 k))^(2/5) with k = 4/3 E* sqrt(R*), and duration 2 (d_max / v) I where
// I = int_0^1 (1 - x^(5/2))^(-1/2) dx = B(2/5, 1/2) / (5/2).
struct HertzTheory {
  double max_overlap, duration;
};
HertzTheory hertz_theory(double e_star, double r_star, double m_star, double v) {
  const double k = 4.0 / 3.0 * e_star * std::sqrt(r_star);
  const double dmax = std::pow(5.0 * m_star * v * v / (4.0 * k), 0.4);
  const double integral = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9) / 2.5;
  return {dmax, 2.0 * dmax / v * integral};
}

}  // namespace

TEST_CASE("two equal spheres: Hertz contact duration and maximum overlap within 1%", "[contact]") {
  const double r = 2e-3, v = 1.0;  // each sphere approaches at 0.5 m/s
  World w = make_world(1.0, 0.0);
  const std::size_t a = w.spheres.add(Vec3(-r - 1e-5, 0, 0), r, 2630.0, 0, 1);
  const std::size_t b = w.spheres.add(Vec3(r + 1e-5, 0, 0), r, 2630.0, 0, 2);
  w.spheres.v[a] = Vec3(0.5 * v, 0, 0);
  w.spheres.v[b] = Vec3(-0.5 * v, 0, 0);
  const PairConstants& pc = w.materials.pair(0, 0);
  const double m = w.spheres.mass[a];
  const HertzTheory th = hertz_theory(pc.e_star, 0.5 * r, 0.5 * m, v);
  w.params.dt = th.duration / 4000.0;
  REQUIRE(w.initialise().ok);

  double t_start = -1, t_end = -1, dmax = 0;
  for (int k = 0; k < 400000 && t_end < 0; ++k) {
    REQUIRE(w.step().ok);
    const double dn = 2 * r - (w.spheres.x[a] - w.spheres.x[b]).norm();
    if (dn > 0 && t_start < 0) t_start = w.time - 0.5 * w.dt;
    if (dn <= 0 && t_start >= 0) t_end = w.time - 0.5 * w.dt;
    dmax = std::max(dmax, dn);
  }
  REQUIRE(t_end > 0);
  CHECK(dmax == Approx(th.max_overlap).epsilon(0.01));
  CHECK(t_end - t_start == Approx(th.duration).epsilon(0.01));
  // Elastic: the spheres separate at the approach speed.
  CHECK((w.spheres.v[b] - w.spheres.v[a]).x() == Approx(v).epsilon(0.01));
}

TEST_CASE("sphere-wall impact: achieved restitution matches the input for e = 0.2, 0.5, 0.9", "[contact]") {
  for (const double e : {0.2, 0.5, 0.9}) {
    const double r = 1e-3, v0 = 2.0;
    World w = make_world(e, 0.0);
    w.walls.push_back(Wall::infinite_plane(Vec3::Zero(), Vec3::UnitZ()));
    w.walls.back().material = 0;
    const std::size_t k = w.spheres.add(Vec3(0, 0, r + 1e-6), r, 2630.0, 0, 1);
    w.spheres.v[k] = Vec3(0, 0, -v0);
    w.params.dt = 0.02 * w.rayleigh_time_step();
    REQUIRE(w.initialise().ok);
    bool touched = false;
    for (int s = 0; s < 200000; ++s) {
      REQUIRE(w.step().ok);
      const bool touching = w.spheres.x[k].z() < r;
      if (touching) touched = true;
      if (touched && !touching) break;
    }
    INFO("e = " << e);
    CHECK(w.spheres.v[k].z() / v0 == Approx(e).epsilon(0.02));
  }
}

TEST_CASE("oblique impact: a grazing impact slides, a steep one with high friction sticks", "[contact]") {
  // Maw, Barber & Fawcett (1976) / Thornton et al. (2013): with tangential-to-normal incidence
  // ratio psi = 2 v_t / (mu v_n (1 + e)) greater than ~ (1 + 1/k) the sphere slides throughout
  // and leaves with v_t' = v_t - mu (1 + e) v_n (Coulomb impulse), the rebound spin is
  // 5 mu (1 + e) v_n / (2 r) for a solid sphere; a small psi means it sticks and the tangential
  // velocity at the contact point reverses or nearly vanishes instead.
  const double r = 1e-3, vn = 1.0, e = 0.5;
  auto run = [&](double mu, double vt) {
    World w = make_world(e, mu);
    w.walls.push_back(Wall::infinite_plane(Vec3::Zero(), Vec3::UnitZ()));
    w.walls.back().material = 0;
    const std::size_t k = w.spheres.add(Vec3(0, 0, r + 1e-6), r, 2630.0, 0, 1);
    w.spheres.v[k] = Vec3(vt, 0, -vn);
    w.params.dt = 0.02 * w.rayleigh_time_step();
    REQUIRE(w.initialise().ok);
    bool touched = false;
    for (int s = 0; s < 200000; ++s) {
      REQUIRE(w.step().ok);
      const bool touching = w.spheres.x[k].z() < r;
      if (touching) touched = true;
      if (touched && !touching) break;
    }
    return std::pair<Vec3, Vec3>(w.spheres.v[k], w.spheres.w[k]);
  };
  SECTION("sliding throughout") {
    const double mu = 0.1, vt = 2.0;  // psi = 2*2/(0.1*1.5) = 27
    const auto [v, om] = run(mu, vt);
    CHECK(v.z() == Approx(e * vn).epsilon(0.02));
    CHECK(v.x() == Approx(vt - mu * (1 + e) * vn).epsilon(0.01));
    // The friction impulse turns the sphere: w_y' = 5 (vt - v_x') / (2 r) for a solid sphere.
    CHECK(om.y() == Approx(2.5 * (vt - v.x()) / r).epsilon(0.01));
    // Against the Coulomb impulse the spin is a little higher (4%): near separation the damped
    // normal force turns attractive, the friction cap is clamped at zero there, so the friction
    // impulse slightly exceeds mu x the net normal impulse.
    CHECK(om.y() == Approx(5.0 * mu * (1 + e) * vn / (2.0 * r)).epsilon(0.04));
  }
  SECTION("sticking") {
    const double mu = 2.0, vt = 0.1;  // psi = 2*0.1/(2*1.5) = 0.067: no gross slip
    const auto [v, om] = run(mu, vt);
    // Coulomb sliding would give v_x' = vt - mu (1 + e) vn < 0; sticking leaves v_x' > 0 and the
    // contact-point slip velocity v_x - r w_y nearly stopped or reversed by the tangential spring.
    CHECK(v.x() > 0.0);
    const double slip = v.x() - r * om.y();
    CHECK(slip < 0.3 * vt);
    CHECK(slip > -vt);
    // Angular momentum about the contact point is conserved: I w_y + m r v_x = m r vt.
    CHECK(0.4 * r * om.y() + v.x() == Approx(vt).epsilon(0.01));
  }
}
