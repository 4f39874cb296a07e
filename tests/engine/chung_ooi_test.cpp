// Chung & Ooi 2011 (Granular Matter 13:643-656), "Benchmark tests for verifying discrete element
// modelling codes at particle impact level", Tests 1-8, against their analytic solutions:
// Hertz theory for the normal impacts (Tests 1-3) and the rigid-body impulse theory of an
// oblique impact that slides throughout (Tests 4-8; Maw, Barber & Fawcett 1976, Thornton's
// normalised quantities). Each test runs with the options the analytic solution assumes
// (a friction impulse of mu x the normal impulse, a realised restitution e, the sphere's radius
// as lever arm), and with the engine's defaults against the engine's own law (the same impulse
// theory with the friction impulse mu x the impulse of the positive normal force, integrated
// here from the law's one-dimensional equation).
//
// Material data as the paper's Table 1 gives them: Young's modulus E (Pa), Poisson's ratio nu,
// density (kg/m^3); the engine takes G = E / (2 (1 + nu)). A "rigid plane" is a wall 1000 times
// stiffer than the sphere (as Yade's scripts of these benchmarks do); its E enters E* below.
//
// Rigid-body sliding throughout (solid sphere, I = 2/5 m r^2, so 1/K = m r^2 / I = 5/2): the
// normal impulse is J_n = (1 + e) m* v_n, the friction impulse mu J_n opposes the slip; a sphere
// of mass m leaves with its tangential velocity changed by mu J_n / m and its spin by
// mu J_n r / I. It slides throughout while the contact-point slip exceeds the change it
// suffers, (1 + 1/K) mu J_n (1/m_1 + 1/m_2), i.e. Thornton's Psi_1 = 2 v_ct / (mu (1 + e) v_n) >= 7
// for a sphere on a plane; then Psi_2 = 2 v'_ct / (mu (1 + e) v_n) = Psi_1 - 7.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/world.hpp"

using namespace bpmcal::engine;

namespace {

constexpr double pi = 3.14159265358979323846;

Material material(const char* name, double youngs, double poisson, double density) {
  return {name, density, youngs / (2.0 * (1.0 + poisson)), poisson};
}
// Table 1 of the paper (and the Yade / PySPH scripts of the benchmarks).
const Material glass = material("glass", 4.8e10, 0.20, 2800.0);          // Test 1
const Material limestone = material("limestone", 2.0e10, 0.25, 2500.0);  // Test 1
const Material al_alloy = material("al_alloy", 7.0e10, 0.33, 2700.0);    // Tests 2, 4, 6, 7, 8
const Material mg_alloy = material("mg_alloy", 4.0e10, 0.35, 1800.0);    // Test 2
const Material al_oxide = material("al_oxide", 3.8e11, 0.23, 4000.0);    // Tests 3, 4
const Material cast_iron = material("cast_iron", 1.0e11, 0.25, 7000.0);  // Test 3
const Material steel = material("steel", 2.08e11, 0.30, 7850.0);         // Test 5
const Material polyethylene = material("polyethylene", 1.0e9, 0.40, 1400.0);  // Test 5
const Material nylon = material("nylon", 2.5e9, 0.40, 1000.0);           // Test 6
const Material copper = material("copper", 1.2e11, 0.35, 8900.0);        // Test 7

Material rigid(const Material& m) {
  Material r = m;
  r.name = "rigid";
  r.shear_modulus *= 1000.0;
  return r;
}

double e_star(const Material& a, const Material& b) {  // Hertz's equivalent modulus (Pa)
  return 1.0 / ((1.0 - a.poisson * a.poisson) / a.youngs_modulus() +
                (1.0 - b.poisson * b.poisson) / b.youngs_modulus());
}
double sphere_mass(const Material& m, double r) { return m.density * 4.0 / 3.0 * pi * r * r * r; }

// Hertz (1882): an elastic impact at approach speed v. Maximum overlap
// (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), maximum force 4/3 E* sqrt(R*) d^(3/2), duration
// 2 (d_max / v) int_0^1 (1 - x^(5/2))^(-1/2) dx.
struct Hertz {
  double overlap, force, duration;
};
Hertz hertz(double es, double rs, double ms, double v) {
  const double d = std::pow(15.0 * ms * v * v / (16.0 * es * std::sqrt(rs)), 0.4);
  const double integral = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9) / 2.5;
  return {d, 4.0 / 3.0 * es * std::sqrt(rs) * std::pow(d, 1.5), 2.0 * d / v * integral};
}

// The law's normal equation, scaled (m* = 1, approach speed 1, length (m* v^2 / k)^(2/5)):
// x'' = -F, F = x^(3/2) + D sqrt(3/2) x^(1/4) x' (thesis Eq. 2, 3, 8 with the damping factor
// D = -2 sqrt(5/6) beta), clamped at 0 when `clamp`. Integrated by RK4 with small steps, it gives
// the restitution and the impulse of the positive part of F over the net impulse 1 + e.
struct NormalImpact {
  double restitution, positive_over_net;
};
NormalImpact normal_impact(double d, bool clamp) {
  const double c = d * std::sqrt(1.5);
  const auto force = [&](double x, double v) {
    if (x <= 0.0) return 0.0;
    const double f = x * std::sqrt(x) + c * std::sqrt(std::sqrt(x)) * v;
    return clamp ? std::max(f, 0.0) : f;
  };
  const double h = 2e-5;
  double x = 0.0, v = 1.0, jpos = 0.0;
  for (long k = 0; k < 100000000; ++k) {
    const double k1x = v, k1v = -force(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = -force(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = -force(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = -force(x + h * k3x, v + h * k3v);
    const double f = (k1v + 2.0 * k2v + 2.0 * k3v + k4v) / 6.0;  // mean -F over the step
    if (f < 0.0) jpos -= f * h;
    x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    v += h * f;
    if (x <= 0.0 && v < 0.0) break;
  }
  return {-v, jpos / (1.0 - v)};
}
double eq7_factor(double e) {
  const double l = std::log(e);
  return -2.0 * std::sqrt(5.0 / 6.0) * l / std::sqrt(l * l + pi * pi);
}

// The options Chung & Ooi's analytic solutions assume: the normal force never pulls, so the
// friction impulse is mu x the normal impulse; the damping realises e under that clamp; forces
// act at the sphere's radius.
Interaction paper(double mu, double e) {
  Interaction in{mu, e, 0.0};
  in.no_tension = true;
  in.clamped_damping = ClampedDamping::restitution;
  in.lever_arm = LeverArm::radius;
  return in;
}
Interaction defaults(double mu, double e) { return Interaction{mu, e, 0.0}; }

struct Outcome {
  Vec3 v, w;            // of sphere a after the impact (m/s, rad/s)
  Vec3 v2, w2;          // of sphere b (two-sphere impacts)
  double max_force = 0, max_overlap = 0, duration = 0;  // (N, m, s)
};

// Sphere (radius r) on a plane z = 0 of material `plane`, arriving with v0 and spin w0, run
// until the contact has ended; dt = 1/2000 of the Hertz duration.
Outcome sphere_plane(const Material& sphere, const Material& plane, const Interaction& in, double r,
                     const Vec3& v0, const Vec3& w0) {
  World w;
  w.materials.clear();
  w.materials.add(sphere, in);
  w.materials.add(plane, in);
  w.materials.set_interaction(0, 1, in);
  w.params.gravity = Vec3::Zero();
  w.walls.push_back(Wall::infinite_plane(Vec3::Zero(), Vec3::UnitZ()));
  w.walls.back().material = 1;
  const std::size_t k = w.spheres.add(Vec3(0, 0, r), r, sphere.density, 0, 1);
  w.spheres.v[k] = v0;
  w.spheres.w[k] = w0;
  const double m = w.spheres.mass[k];
  w.params.dt = hertz(e_star(sphere, plane), r, m, -v0.z()).duration / 2000.0;
  REQUIRE(w.initialise().ok);
  Outcome o;
  bool touched = false;
  for (int s = 0; s < 1000000; ++s) {
    REQUIRE(w.step().ok);
    const double dn = r - w.spheres.x[k].z();
    if (dn > 0.0) {
      touched = true;
      o.duration += w.dt;
      o.max_overlap = std::max(o.max_overlap, dn);
      o.max_force = std::max(o.max_force, -w.walls[0].force.z());
    } else if (touched) {
      break;
    }
  }
  REQUIRE(touched);
  o.v = w.spheres.v[k];
  o.w = w.spheres.w[k];
  return o;
}

// Sphere a (radius ra, at -x) and b (rb, at +x) meeting along x, run until they separate.
Outcome two_spheres(const Material& ma, const Material& mb, const Interaction& in, double ra, double rb,
                    const Vec3& va, const Vec3& wa, const Vec3& vb, const Vec3& wb) {
  World w;
  w.materials.clear();
  w.materials.add(ma, in);
  w.materials.add(mb, in);
  w.materials.set_interaction(0, 1, in);
  w.params.gravity = Vec3::Zero();
  const std::size_t a = w.spheres.add(Vec3(-ra, 0, 0), ra, ma.density, 0, 1);
  const std::size_t b = w.spheres.add(Vec3(rb, 0, 0), rb, mb.density, 1, 2);
  w.spheres.v[a] = va;
  w.spheres.w[a] = wa;
  w.spheres.v[b] = vb;
  w.spheres.w[b] = wb;
  const double mstar = 1.0 / (1.0 / w.spheres.mass[a] + 1.0 / w.spheres.mass[b]);
  w.params.dt = hertz(e_star(ma, mb), ra * rb / (ra + rb), mstar, (va - vb).x()).duration / 2000.0;
  REQUIRE(w.initialise().ok);
  Outcome o;
  bool touched = false;
  for (int s = 0; s < 1000000; ++s) {
    REQUIRE(w.step().ok);
    const double dn = ra + rb - (w.spheres.x[b] - w.spheres.x[a]).norm();
    if (dn > 0.0) {
      touched = true;
      o.duration += w.dt;
      o.max_overlap = std::max(o.max_overlap, dn);
      o.max_force = std::max(o.max_force, w.spheres.f[b].norm());
    } else if (touched) {
      break;
    }
  }
  REQUIRE(touched);
  o.v = w.spheres.v[a];
  o.w = w.spheres.w[a];
  o.v2 = w.spheres.v[b];
  o.w2 = w.spheres.w[b];
  return o;
}

}  // namespace

TEST_CASE("Chung & Ooi Test 1: two identical spheres, elastic: Hertz force, overlap, duration within 1%",
          "[contact][chung_ooi]") {
  // r = 0.01 m, each sphere at 10 m/s towards the other (approach 20 m/s).
  for (const Material& m : {glass, limestone}) {
    const double r = 0.01, v = 10.0;
    const Outcome o = two_spheres(m, m, defaults(0.0, 1.0), r, r, Vec3(v, 0, 0), Vec3::Zero(), Vec3(-v, 0, 0),
                                  Vec3::Zero());
    const Hertz th = hertz(e_star(m, m), 0.5 * r, 0.5 * sphere_mass(m, r), 2.0 * v);
    INFO(m.name);
    CHECK(o.max_force == Approx(th.force).epsilon(0.01));
    CHECK(o.max_overlap == Approx(th.overlap).epsilon(0.01));
    CHECK(o.duration == Approx(th.duration).epsilon(0.01));
    CHECK(o.v.x() == Approx(-v).epsilon(0.01));  // elastic: they swap velocities
  }
}

TEST_CASE("Chung & Ooi Test 2: sphere on a rigid plane, elastic: Hertz force, overlap, duration within 1%",
          "[contact][chung_ooi]") {
  // r = 0.1 m at 0.2 m/s.
  for (const Material& m : {al_alloy, mg_alloy}) {
    const double r = 0.1, v = 0.2;
    const Outcome o = sphere_plane(m, rigid(m), defaults(0.0, 1.0), r, Vec3(0, 0, -v), Vec3::Zero());
    const Hertz th = hertz(e_star(m, rigid(m)), r, sphere_mass(m, r), v);
    INFO(m.name);
    CHECK(o.max_force == Approx(th.force).epsilon(0.01));
    CHECK(o.max_overlap == Approx(th.overlap).epsilon(0.01));
    CHECK(o.duration == Approx(th.duration).epsilon(0.01));
    CHECK(o.v.z() == Approx(v).epsilon(0.01));
  }
}

TEST_CASE("Chung & Ooi Test 3: normal impacts realise the restitution asked for, 0 to 1, within 1%",
          "[contact][chung_ooi]") {
  // r = 2.5 mm at 3.9 m/s on a rigid plane.
  const double r = 0.0025, v = 3.9;
  for (const Material& m : {al_oxide, cast_iron}) {
    INFO(m.name);
    SECTION("the default law (Eq. 3 may pull): e exactly, by Eq. 7") {
      for (const double e : {0.2, 0.4, 0.6, 0.8, 1.0}) {
        INFO("e = " << e);
        const Outcome o = sphere_plane(m, rigid(m), defaults(0.0, e), r, Vec3(0, 0, -v), Vec3::Zero());
        CHECK(o.v.z() / v == Approx(e).epsilon(0.01));
      }
    }
    SECTION("clamped with the solved damping: e exactly; clamped with Eq. 7: the faster rebound of the law") {
      for (const double e : {0.05, 0.2, 0.5, 0.8}) {
        INFO("e = " << e);
        const Outcome o = sphere_plane(m, rigid(m), paper(0.0, e), r, Vec3(0, 0, -v), Vec3::Zero());
        CHECK(o.v.z() / v == Approx(e).epsilon(0.01));
        Interaction eq7 = defaults(0.0, e);
        eq7.no_tension = true;
        const Outcome c = sphere_plane(m, rigid(m), eq7, r, Vec3(0, 0, -v), Vec3::Zero());
        CHECK(c.v.z() / v == Approx(normal_impact(eq7_factor(e), true).restitution).epsilon(0.01));
        if (e <= 0.5) CHECK(c.v.z() / v > 1.02 * e);  // the clamp's bias is large at low e
      }
    }
  }
}

TEST_CASE("restitution 0: with the pull allowed nothing rebounds (critical damping); the clamp's own limit",
          "[contact][chung_ooi]") {
  const double r = 0.0025, v = 3.9;
  CHECK(hertz_mindlin_beta(0.0) == -1.0);
  // Eq. 3 at beta = -1: the sphere comes to rest at vanishing overlap; after a time of ten Hertz
  // durations it is still inside the contact zone and nearly at rest.
  World w;
  w.materials.clear();
  w.materials.add(al_oxide, defaults(0.0, 0.0));
  w.materials.add(rigid(al_oxide), defaults(0.0, 0.0));
  w.materials.set_interaction(0, 1, defaults(0.0, 0.0));
  w.params.gravity = Vec3::Zero();
  w.walls.push_back(Wall::infinite_plane(Vec3::Zero(), Vec3::UnitZ()));
  const std::size_t k = w.spheres.add(Vec3(0, 0, r), r, al_oxide.density, 0, 1);
  w.spheres.v[k] = Vec3(0, 0, -v);
  const double tc = hertz(e_star(al_oxide, rigid(al_oxide)), r, w.spheres.mass[k], v).duration;
  w.params.dt = tc / 2000.0;
  REQUIRE(w.initialise().ok);
  REQUIRE(w.advance(20000).ok);
  CHECK(w.spheres.x[k].z() < r);
  CHECK(std::abs(w.spheres.v[k].z()) < 0.01 * v);
  // Clamped, Eq. 7's beta = -1 lets the sphere go at the clamp's restitution (0.135).
  Interaction eq7 = defaults(0.0, 0.0);
  eq7.no_tension = true;
  const Outcome c = sphere_plane(al_oxide, rigid(al_oxide), eq7, r, Vec3(0, 0, -v), Vec3::Zero());
  CHECK(c.v.z() / v == Approx(normal_impact(2.0 * std::sqrt(5.0 / 6.0), true).restitution).epsilon(0.01));
  // The solved clamped damping refuses e below its floor, naming the field.
  Interaction low = paper(0.0, 0.005);
  CHECK(validate(low).find("restitution") == 0);
  CHECK(validate(paper(0.0, kMinClampedRestitution)).empty());
  CHECK(validate(defaults(0.0, 0.0)).empty());
}

TEST_CASE("Chung & Ooi Test 4: oblique impacts at 3.9 m/s sliding throughout: rigid-body values within 1%",
          "[contact][chung_ooi]") {
  // r = 2.5 mm, mu = 0.092; Al oxide e = 0.98, Al alloy e = 0.5. Sliding throughout from
  // tan(theta) >= 3.5 mu (1 + e) (32.5 and 25.8 degrees): tangential restitution
  // v'_t / v_t = 1 - mu (1 + e) / tan(theta), spin w' = 5 mu (1 + e) v_n / (2 r).
  const double r = 0.0025, v = 3.9, mu = 0.092;
  for (const auto& [m, e] : {std::pair<Material, double>{al_oxide, 0.98}, {al_alloy, 0.5}}) {
    for (const double deg : {40.0, 55.0, 70.0, 85.0}) {
      const double th = deg * pi / 180.0, vn = v * std::cos(th), vt = v * std::sin(th);
      INFO(m.name << " at " << deg << " degrees");
      const Outcome o = sphere_plane(m, rigid(m), paper(mu, e), r, Vec3(vt, 0, -vn), Vec3::Zero());
      CHECK(o.v.x() / vt == Approx(1.0 - mu * (1.0 + e) / std::tan(th)).epsilon(0.01));
      CHECK(o.w.y() == Approx(5.0 * mu * (1.0 + e) * vn / (2.0 * r)).epsilon(0.01));
      CHECK(o.v.z() == Approx(e * vn).epsilon(0.01));
      // The engine's defaults: the friction impulse is mu x the positive normal impulse.
      const double ratio = e < 1.0 ? normal_impact(eq7_factor(e), false).positive_over_net : 1.0;
      const Outcome d = sphere_plane(m, rigid(m), defaults(mu, e), r, Vec3(vt, 0, -vn), Vec3::Zero());
      CHECK(d.v.x() / vt == Approx(1.0 - ratio * mu * (1.0 + e) / std::tan(th)).epsilon(0.01));
      CHECK(d.w.y() == Approx(ratio * 5.0 * mu * (1.0 + e) * vn / (2.0 * r)).epsilon(0.01));
    }
  }
}

TEST_CASE("Chung & Ooi Test 5: v_n = 5 m/s, rising v_t: Psi_2 = Psi_1 - 7 and spin 5 sliding, within 1%",
          "[contact][chung_ooi]") {
  // Steel and polyethylene, r = 10 um, mu = 0.3, e = 1, on a plane of the same material. With
  // e = 1, Psi_1 = v_t / (mu v_n); sliding throughout for Psi_1 >= 7, where
  // Psi_2 = (v'_t - r w') / (mu v_n) = Psi_1 - 7 and r w' / (mu v_n) = 5 (both in the rigid-body
  // theory, which takes the lever arm to be r).
  const double r = 1e-5, vn = 5.0, mu = 0.3;
  for (const Material& m : {steel, polyethylene}) {
    for (const double psi1 : {8.0, 10.0, 14.0, 20.0}) {
      INFO(m.name << ", Psi_1 = " << psi1);
      const double vt = psi1 * mu * vn;
      const Outcome o = sphere_plane(m, m, paper(mu, 1.0), r, Vec3(vt, 0, -vn), Vec3::Zero());
      const double psi2 = (o.v.x() - r * o.w.y()) / (mu * vn);
      CHECK(psi2 == Approx(psi1 - 7.0).epsilon(0.01));
      CHECK(r * o.w.y() / (mu * vn) == Approx(5.0).epsilon(0.01));
    }
  }
}

TEST_CASE("Chung & Ooi Test 5 with the default lever arm r - dn/2: the spin of the arm integrated over Hertz",
          "[contact][chung_ooi]") {
  // The friction mu F_n acts at r - dn/2: the spin impulse is mu (J_n r - 1/2 int dn F_n dt).
  // Over an elastic Hertz impact int dn F dt = d_max J_n x (the mean of x over the scaled
  // impulse, from the scaled equation): the spin falls short of the rigid-body 5 mu v_n / r by
  // the fraction d_max / (2 r) x that mean, 1 % for polyethylene at 5 m/s.
  const double r = 1e-5, vn = 5.0, mu = 0.3;
  // mean of x weighted by F over the scaled elastic impact, x'' = -x^(3/2)
  double x = 0.0, v = 1.0, jx = 0.0, j = 0.0;
  const double h = 1e-5;
  while (!(x <= 0.0 && v < 0.0)) {
    const double f = x > 0.0 ? x * std::sqrt(x) : 0.0;
    jx += x * f * h;
    j += f * h;
    v -= h * f;
    x += h * v;
  }
  const double mean = jx / j;
  // scaled length (m v^2 / k)^(2/5); Hertz's d_max is (5/4)^(2/5) of it
  const double dmax_scaled = std::pow(1.25, 0.4);
  for (const Material& m : {steel, polyethylene}) {
    const Hertz th = hertz(e_star(m, m), r, sphere_mass(m, r), vn);
    const double shortfall = 0.5 * (th.overlap / dmax_scaled) * mean / r;
    const double vt = 10.0 * mu * vn;
    const Outcome o = sphere_plane(m, m, defaults(mu, 1.0), r, Vec3(vt, 0, -vn), Vec3::Zero());
    INFO(m.name << ": arm shortfall " << shortfall);
    CHECK(r * o.w.y() / (mu * vn) == Approx(5.0 * (1.0 - shortfall)).epsilon(0.002));
    CHECK((o.v.x() - r * o.w.y()) / (mu * vn) == Approx(10.0 - 2.0 - 5.0 * (1.0 - shortfall)).epsilon(0.01));
  }
}

TEST_CASE("Chung & Ooi Test 6: spinning sphere on a plane, v_n = 0.2 m/s: v'_t, w', rebound angle within 1%",
          "[contact][chung_ooi]") {
  // Al alloy and nylon, r = 0.1 m, e = 0.5, mu = 0.4, no initial v_t; spin w0 about y gives the
  // contact point the slip -r w0 along x (n = z points into the sphere, contact at -r z).
  // Sliding throughout for r w0 >= 3.5 mu (1 + e) v_n (w0 >= 4.2 rad/s): v'_t = mu (1 + e) v_n =
  // 0.12 m/s (along +x, against the slip), w' = w0 - 5 mu (1 + e) v_n / (2 r) = w0 - 3 rad/s,
  // v'_n = e v_n, rebound angle atan(v'_t / v'_n) = atan(1.2) = 50.19 degrees.
  const double r = 0.1, vn = 0.2, mu = 0.4, e = 0.5;
  const double ratio = normal_impact(eq7_factor(e), false).positive_over_net;
  for (const Material& m : {al_alloy, nylon}) {
    for (const double w0 : {5.0, 7.0, 12.0, 21.0}) {
      INFO(m.name << ", w0 = " << w0);
      const Outcome o = sphere_plane(m, rigid(m), paper(mu, e), r, Vec3(0, 0, -vn), Vec3(0, w0, 0));
      CHECK(o.v.x() == Approx(mu * (1.0 + e) * vn).epsilon(0.01));
      CHECK(o.w.y() == Approx(w0 - 2.5 * mu * (1.0 + e) * vn / r).epsilon(0.01));
      CHECK(o.v.z() == Approx(e * vn).epsilon(0.01));
      CHECK(std::atan2(o.v.x(), o.v.z()) * 180.0 / pi == Approx(std::atan(1.2) * 180.0 / pi).epsilon(0.01));
      // the contact patch's rebound angle: its velocity v'_t - r w' against v'_n
      const double patch = mu * (1.0 + e) * vn - r * (w0 - 2.5 * mu * (1.0 + e) * vn / r);
      CHECK(std::atan2(o.v.x() - r * o.w.y(), o.v.z()) == Approx(std::atan2(patch, e * vn)).epsilon(0.01));
      // Defaults: mu x the positive normal impulse (3.35 % above mu J_n at e = 0.5).
      const Outcome d = sphere_plane(m, rigid(m), defaults(mu, e), r, Vec3(0, 0, -vn), Vec3(0, w0, 0));
      CHECK(d.v.x() == Approx(ratio * mu * (1.0 + e) * vn).epsilon(0.01));
      CHECK(d.w.y() == Approx(w0 - ratio * 2.5 * mu * (1.0 + e) * vn / r).epsilon(0.01));
      CHECK(d.v.z() == Approx(e * vn).epsilon(0.01));
      const double dpatch = ratio * mu * (1.0 + e) * vn - r * (w0 - ratio * 2.5 * mu * (1.0 + e) * vn / r);
      CHECK(std::atan2(d.v.x() - r * d.w.y(), d.v.z()) == Approx(std::atan2(dpatch, e * vn)).epsilon(0.01));
    }
  }
  CHECK(ratio == Approx(1.0335).epsilon(0.001));  // the defaults' excess, as measured in the issue
}

TEST_CASE("Chung & Ooi Test 7: two identical spinning spheres, v_n = 0.2 m/s each: v'_t and w' within 1%",
          "[contact][chung_ooi]") {
  // Al alloy and copper, r = 0.1 m, e = 0.5, mu = 0.4, both spinning at w about z (slip 2 r w at
  // the contact). m* = m/2 and an approach of 0.4 m/s: J_n = (1 + e) m 0.2. Sliding throughout
  // for w >= 4.2 rad/s: each leaves with v'_t = mu (1 + e) 0.2 = 0.12 m/s and w' = w - 3 rad/s.
  const double r = 0.1, vn = 0.2, mu = 0.4, e = 0.5;
  const double ratio = normal_impact(eq7_factor(e), false).positive_over_net;
  for (const Material& m : {al_alloy, copper}) {
    for (const double w0 : {5.0, 9.0, 22.0}) {
      INFO(m.name << ", w = " << w0);
      const Vec3 spin(0, 0, w0);
      const Outcome o = two_spheres(m, m, paper(mu, e), r, r, Vec3(vn, 0, 0), spin, Vec3(-vn, 0, 0), spin);
      // Sphere a's contact point (+r x) moves at w x r x = +r w y; friction pushes a along -y.
      CHECK(o.v.y() == Approx(-mu * (1.0 + e) * vn).epsilon(0.01));
      CHECK(o.v2.y() == Approx(mu * (1.0 + e) * vn).epsilon(0.01));
      CHECK(o.w.z() == Approx(w0 - 2.5 * mu * (1.0 + e) * vn / r).epsilon(0.01));
      CHECK(o.w2.z() == Approx(w0 - 2.5 * mu * (1.0 + e) * vn / r).epsilon(0.01));
      CHECK(o.v.x() == Approx(-e * vn).epsilon(0.01));
      const Outcome d = two_spheres(m, m, defaults(mu, e), r, r, Vec3(vn, 0, 0), spin, Vec3(-vn, 0, 0), spin);
      CHECK(d.v.y() == Approx(-ratio * mu * (1.0 + e) * vn).epsilon(0.01));
      CHECK(d.w.z() == Approx(w0 - ratio * 2.5 * mu * (1.0 + e) * vn / r).epsilon(0.01));
    }
  }
}

TEST_CASE("Chung & Ooi Test 8: two spheres of different size, one spinning: rigid-body impulses within 1%",
          "[contact][chung_ooi]") {
  // Al alloy, r_a = 0.1 m and r_b = 0.05 m, each at 0.2 m/s towards the other, a spinning at w
  // about z, e = 0.5, mu = 0.4 (sizes and speeds chosen here; the impulse theory holds for any).
  // J_n = (1 + e) m* 0.4; sliding throughout while r_a w >= 3.5 mu J_n (1/m_a + 1/m_b).
  const double ra = 0.1, rb = 0.05, vn = 0.2, mu = 0.4, e = 0.5;
  const double ma = sphere_mass(al_alloy, ra), mb = sphere_mass(al_alloy, rb);
  const double mstar = ma * mb / (ma + mb);
  const double jt = mu * (1.0 + e) * mstar * 2.0 * vn;
  const double w_slide = 3.5 * jt * (1.0 / ma + 1.0 / mb) / ra;
  for (const double w0 : {1.2 * w_slide, 3.0 * w_slide}) {
    INFO("w = " << w0 << " (sliding from " << w_slide << ")");
    const Outcome o = two_spheres(al_alloy, al_alloy, paper(mu, e), ra, rb, Vec3(vn, 0, 0), Vec3(0, 0, w0),
                                  Vec3(-vn, 0, 0), Vec3::Zero());
    CHECK(o.v.y() == Approx(-jt / ma).epsilon(0.01));
    CHECK(o.v2.y() == Approx(jt / mb).epsilon(0.01));
    CHECK(o.w.z() == Approx(w0 - jt * ra / (0.4 * ma * ra * ra)).epsilon(0.01));
    CHECK(o.w2.z() == Approx(-jt * rb / (0.4 * mb * rb * rb)).epsilon(0.01));
    // normal: the relative velocity reverses with e
    CHECK((o.v2 - o.v).x() == Approx(e * 2.0 * vn).epsilon(0.01));
  }
}

TEST_CASE("clamped damping factor: D = 0 at e = 1 and the scaled impact rebounds at e", "[contact]") {
  CHECK(clamped_damping_factor(1.0) == 0.0);
  for (const double e : {0.01, 0.1, 0.5, 0.9}) {
    INFO("e = " << e);
    CHECK(normal_impact(clamped_damping_factor(e), true).restitution == Approx(e).epsilon(1e-4));
  }
  // Without the clamp, Eq. 7's factor is the exact one (Eq. 3's known property).
  for (const double e : {0.1, 0.5, 0.9})
    CHECK(normal_impact(eq7_factor(e), false).restitution == Approx(e).epsilon(1e-4));
}
