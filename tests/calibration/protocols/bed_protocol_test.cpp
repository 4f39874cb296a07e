// The bed test's compression stage against Hertz (a layer of unbonded spheres), the piston work
// against the integral of F dx and the stored Hertz energy, and a small bonded bed: mass and
// sieve balances, reproducibility and thread-count independence.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <numbers>

#include "calibration/calibrate/bed_target.hpp"
#include "calibration/protocols/bed_protocol.hpp"
#include "calibration/protocols/bed_result_hash.hpp"
#include "calibration/protocols/cluster_source.hpp"

using namespace bpmcal;
using engine::Vec3;

namespace {

// A 3 x 3 layer of equal rock spheres on a steel floor, the piston touching their tops.
struct Layer {
  engine::World w;
  double R = 5e-3;
  std::size_t n = 9;
};

void build_layer(Layer& L) {
  engine::World& w = L.w;
  w.materials.clear();
  const auto rock = w.materials.add(engine::Material::rock(), engine::Interaction::rock_rock());
  const auto steel = w.materials.add(engine::Material::steel(), engine::Interaction::rock_steel());
  w.materials.set_interaction(rock, steel, engine::Interaction::rock_steel());
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      w.spheres.add(Vec3(3.0 * L.R * (a - 1), 3.0 * L.R * (b - 1), L.R), L.R, 2630.0, rock,
                    static_cast<std::uint64_t>(3 * a + b));
  w.params.gravity = Vec3::Zero();
  w.params.dt_fraction = 0.2;
  engine::Wall floor = engine::Wall::infinite_plane(Vec3::Zero(), Vec3::UnitZ());
  floor.material = steel;
  engine::Wall piston = engine::Wall::infinite_plane(Vec3(0.0, 0.0, 2.0 * L.R), -Vec3::UnitZ());
  piston.material = steel;
  w.walls = {floor, piston};
  REQUIRE(w.initialise().ok);
}

double e_star_rock_steel() {
  const engine::Material r = engine::Material::rock(), s = engine::Material::steel();
  // thesis Eq. 4
  return 1.0 / ((1.0 - r.poisson * r.poisson) / r.youngs_modulus() + (1.0 - s.poisson * s.poisson) / s.youngs_modulus());
}

std::vector<calib::ClusterTemplate> small_templates() { return {calib::fcc_ball(1e-3, 3.1e-3)}; }

calib::BedFeed small_feed(std::size_t particles = 6) {
  calib::BedFeed f;
  f.sieves.sieve_m = {9e-3, 7e-3, 5.6e-3};
  f.sieves.retained_kg = {0.0, 60.0, 40.0, 0.0};
  f.particles = particles;
  f.seed = 3;
  return f;
}

calib::BedOptions small_options() {
  calib::BedOptions o;
  o.settle.min_time = 5e-4;
  o.settle.max_time = 1.5e-3;
  o.settle.kinetic_per_mass = 1e-3;
  o.piston.speed = 0.5;
  o.piston.target = calib::BedTarget::strain;
  o.piston.target_value = 0.04;
  o.piston.contact_threshold_N = 5.0;
  o.piston.analysis_points = 5;
  o.snapshots = 2;
  return o;
}

calib::SpbMaterial weak_material() {
  calib::SpbMaterial m;
  // Weak bonds so that a short compression breaks some.
  m.formation.sigma_c = engine::StrengthDistribution::constant_value(2e6);
  m.formation.tau_c = engine::StrengthDistribution::constant_value(2e6);
  return m;
}

}  // namespace

TEST_CASE("bed piston: a layer of unbonded spheres gives the Hertz force and energy", "[bed][hertz]") {
  Layer L;
  build_layer(L);
  calib::PistonOptions o;
  o.speed = 0.002;
  o.target = calib::BedTarget::strain;
  o.target_value = 0.02;  // 0.2 mm, overlap 0.1 mm per contact
  o.contact_threshold_N = 0.5;
  o.sample_spacing = 1e-6;
  const double area = 0.01;
  const calib::CompressionResult c = calib::compress_bed(L.w, 1, 0, area, o, 2.0 * L.R);
  REQUIRE(c.ok);
  REQUIRE(c.contact);
  REQUIRE(c.stop_reason == "target strain");
  const double es = e_star_rock_steel();
  const double travel0 = 2.0 * L.R - c.height_m;  // piston travel before the threshold
  double fmax = 0.0;
  int checked = 0;
  for (const auto& s : c.samples) {
    const double delta = 0.5 * (travel0 + s.travel_m);  // two equal contacts in series
    // Hertz: F = 4/3 E* sqrt(R*) delta^(3/2), R* = R against a wall (thesis Eq. 2, 5).
    const double f = static_cast<double>(L.n) * 4.0 / 3.0 * es * std::sqrt(L.R) * std::pow(delta, 1.5);
    CHECK(s.pressure_Pa == Approx(s.force_N / area).epsilon(1e-12));
    CHECK(s.strain == Approx(s.travel_m / c.height_m).epsilon(1e-12));
    if (f > 50.0) {
      // 1 %: damping at 2 mm/s and the sphere's inertia are far below it.
      CHECK(s.force_N == Approx(f).epsilon(0.01));
      ++checked;
    }
    fmax = std::max(fmax, s.force_N);
  }
  CHECK(checked > 50);
  CHECK(fmax > 500.0);
  // The piston's work equals the stored Hertz energy: per contact 8/15 E* sqrt(R) delta^(5/2),
  // two contacts per sphere (damping takes a little: 2 %).
  const auto& last = c.samples.back();
  const double delta = 0.5 * (travel0 + last.travel_m);
  const double stored = static_cast<double>(L.n) * 2.0 * 8.0 / 15.0 * es * std::sqrt(L.R) * std::pow(delta, 2.5);
  // The work recorded since the start includes the approach below the threshold.
  CHECK(last.work_J == Approx(stored).epsilon(0.02));
  // ... and the integral of F dx over the samples (trapezoid, from the threshold on, plus the
  // closed-form work up to the threshold).
  double integral = 0.0;
  for (std::size_t k = 1; k < c.samples.size(); ++k)
    integral += 0.5 * (c.samples[k].force_N + c.samples[k - 1].force_N) * (c.samples[k].travel_m - c.samples[k - 1].travel_m);
  const double before =
      static_cast<double>(L.n) * 2.0 * 8.0 / 15.0 * es * std::sqrt(L.R) * std::pow(0.5 * travel0, 2.5);
  CHECK(last.work_J == Approx(integral + before).epsilon(1e-3));
}

TEST_CASE("bed piston: work equals the integral of force times displacement at any sampling", "[bed][work]") {
  for (double spacing : {1e-6, 1e-5}) {
    Layer L;
    build_layer(L);
    calib::PistonOptions o;
    o.speed = 0.01;
    o.target = calib::BedTarget::force;
    o.target_value = 800.0;
    o.contact_threshold_N = 0.5;
    o.sample_spacing = spacing;
    const calib::CompressionResult c = calib::compress_bed(L.w, 1, 0, 1.0, o, 2.0 * L.R);
    REQUIRE(c.ok);
    CHECK(c.stop_reason == "target force");
    CHECK(c.samples.back().force_N >= 800.0);
    double integral = 0.0;
    for (std::size_t k = 1; k < c.samples.size(); ++k)
      integral +=
          0.5 * (c.samples[k].force_N + c.samples[k - 1].force_N) * (c.samples[k].travel_m - c.samples[k - 1].travel_m);
    const double w = c.samples.back().work_J - c.samples.front().work_J;
    // The trapezoid of a convex F(x) overestimates by ~h^2 F''/12 per step: 0.05 % at 10 um.
    CHECK(integral == Approx(w).epsilon(spacing < 5e-6 ? 1e-4 : 5e-3));
  }
}

TEST_CASE("bed test: a small bonded bed balances mass and sieves", "[bed][protocol]") {
  const auto templates = small_templates();
  calib::BedGeometry g;
  g.die_diameter = 30e-3;
  const calib::BedResult r = calib::run_bed_test(templates, weak_material(), g, small_feed(), small_options());
  REQUIRE(r.ok);
  CHECK(r.stop_reason == "target strain");
  CHECK(r.particles.size() == 6);
  CHECK(r.samples.size() > 10);
  CHECK(r.samples.back().strain >= 0.04);
  CHECK(r.bed_height_m > 0.0);
  CHECK(r.bed_height_m < r.deposit_top_m + 1e-3);
  // Packing of the bed at the contact threshold: solid volume over the die volume below the piston.
  CHECK(r.bed_solid_fraction == Approx(r.solid_volume_m3 / (r.die_area_m2 * r.bed_height_m)).epsilon(1e-12));
  CHECK(r.bed_solid_fraction > 0.1);
  CHECK(r.bed_solid_fraction < 0.74);
  // Mass: particles = fragments = product = feed.
  double pm = 0.0;
  for (const auto& p : r.particles) pm += p.mass_kg;
  CHECK(pm == Approx(r.bed_mass_kg).epsilon(1e-12));
  CHECK(r.fragments.total_mass == Approx(r.bed_mass_kg).epsilon(1e-12));
  CHECK(r.product.total_kg() == Approx(r.bed_mass_kg).epsilon(1e-12));
  CHECK(r.feed.total_kg() == Approx(r.bed_mass_kg).epsilon(1e-12));
  // The poured particles are in their feed classes: all between 5.6 and 9 mm.
  for (const auto& p : r.particles) {
    CHECK(p.size_m >= 5.6e-3 * (1 - 1e-12));
    CHECK(p.size_m < 9e-3);
  }
  const auto feed_pass = r.feed.passing_percent();
  CHECK(feed_pass.front() == Approx(100.0));  // nothing above the top size
  // Specific energy = final piston work / mass; the t10 curve rises with energy.
  CHECK(r.specific_energy_J_kg == Approx(r.samples.back().work_J / r.bed_mass_kg).epsilon(1e-12));
  REQUIRE(r.t10_curve.size() >= 2);
  for (std::size_t k = 1; k < r.t10_curve.size(); ++k) {
    CHECK(r.t10_curve[k].specific_energy_J_kg >= r.t10_curve[k - 1].specific_energy_J_kg);
    CHECK(r.t10_curve[k].broken_bonds >= r.t10_curve[k - 1].broken_bonds);
  }
  CHECK(r.t10_percent == Approx(r.fragments.t10(r.t10_reference_m)));
  // Bonds only inside particles: with no breakage there would be exactly 6 fragments.
  CHECK(r.fragments.fragments.size() >= 6);
  CHECK(r.snapshots.size() == 2);
  // The calibration API gives the same curves.
  calib::BedTargetSetup setup{templates, g, small_feed(), small_options(), {}};
  const calib::BedTargetResult t = calib::run_bed_target(weak_material(), setup, 0.5 * r.specific_energy_J_kg);
  REQUIRE(t.ok);
  CHECK(t.strain.size() == r.samples.size());
  CHECK(t.force_N.back() == r.samples.back().force_N);
  CHECK(t.energy_reached);
  CHECK(t.t10_at_energy <= t.t10_final + 1e-12);
  CHECK(calib::bed_result_hash(t.run) == calib::bed_result_hash(r));
}

TEST_CASE("bed test: a template with an envelope weighs its rock, not its spheres, and the dynamics are the same", "[bed][protocol]") {
  // The same bed twice, the second time with the template stating an envelope 1.5 times its
  // spheres' volume (the rock they were carved from, cluster_template.hpp). The DEM is the same
  // (sphere masses in the world unchanged), so the piston's work and the t10 are; every mass
  // is 1.5 times the spheres' (a particle of equivalent diameter s: density x pi/6 s^3 x 1.5),
  // and the specific energy is the work over that mass, 1 / 1.5 of the spheres' figure.
  auto templates = small_templates();
  calib::BedGeometry g;
  g.die_diameter = 30e-3;
  const calib::BedResult plain = calib::run_bed_test(templates, weak_material(), g, small_feed(), small_options());
  templates[0].envelope_volume = 1.5 * templates[0].solid_volume();
  const calib::BedResult rock = calib::run_bed_test(templates, weak_material(), g, small_feed(), small_options());
  REQUIRE(plain.ok);
  REQUIRE(rock.ok);
  REQUIRE(rock.samples.size() == plain.samples.size());
  CHECK(rock.samples.back().work_J == plain.samples.back().work_J);
  CHECK(rock.t10_percent == Approx(plain.t10_percent).epsilon(1e-12));
  const double density = weak_material().rock.density;
  double sum = 0.0;
  for (std::size_t k = 0; k < rock.particles.size(); ++k) {
    const double s = rock.particles[k].size_m;
    CHECK(rock.particles[k].mass_factor == Approx(1.5));
    CHECK(rock.particles[k].mass_kg == Approx(density * std::numbers::pi / 6.0 * s * s * s * 1.5).epsilon(1e-9));
    CHECK(rock.particles[k].mass_kg == Approx(1.5 * plain.particles[k].mass_kg).epsilon(1e-12));
    sum += rock.particles[k].mass_kg;
  }
  CHECK(rock.bed_mass_kg == Approx(sum).epsilon(1e-12));
  CHECK(rock.fragments.total_mass == Approx(rock.bed_mass_kg).epsilon(1e-12));
  CHECK(rock.product.total_kg() == Approx(rock.bed_mass_kg).epsilon(1e-12));
  CHECK(rock.feed.total_kg() == Approx(rock.bed_mass_kg).epsilon(1e-12));
  CHECK(rock.fragments.largest_mass_fraction == Approx(plain.fragments.largest_mass_fraction).epsilon(1e-12));
  CHECK(rock.specific_energy_J_kg == Approx(plain.specific_energy_J_kg / 1.5).epsilon(1e-12));
  REQUIRE(rock.t10_curve.size() == plain.t10_curve.size());
  CHECK(rock.t10_curve.back().specific_energy_J_kg == Approx(plain.t10_curve.back().specific_energy_J_kg / 1.5).epsilon(1e-12));
  CHECK(rock.t10_curve.back().t10_sieved_percent == Approx(plain.t10_curve.back().t10_sieved_percent).epsilon(1e-12));
}

TEST_CASE("bed test: same seed is bit-identical and 1 and 2 threads agree", "[bed][determinism]") {
  const auto templates = small_templates();
  calib::BedGeometry g;
  g.die_diameter = 30e-3;
  calib::BedOptions o = small_options();
  o.snapshots = 0;
  const calib::BedResult a = calib::run_bed_test(templates, weak_material(), g, small_feed(), o);
  const calib::BedResult b = calib::run_bed_test(templates, weak_material(), g, small_feed(), o);
  o.threads = 2;
  const calib::BedResult c = calib::run_bed_test(templates, weak_material(), g, small_feed(), o);
  REQUIRE(a.ok);
  REQUIRE(a.samples.size() == b.samples.size());
  REQUIRE(a.samples.size() == c.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    CHECK(std::memcmp(&a.samples[k].force_N, &b.samples[k].force_N, sizeof(double)) == 0);
    CHECK(std::memcmp(&a.samples[k].force_N, &c.samples[k].force_N, sizeof(double)) == 0);
  }
  CHECK(calib::bed_result_hash(a) == calib::bed_result_hash(b));
  CHECK(calib::bed_result_hash(a) == calib::bed_result_hash(c));
  // Another seed is another bed.
  calib::BedFeed f = small_feed();
  f.seed = 4;
  o.threads = 1;
  CHECK(calib::bed_result_hash(calib::run_bed_test(templates, weak_material(), g, f, o)) != calib::bed_result_hash(a));
}

TEST_CASE("bed test: an unconfined bed between plates", "[bed][protocol]") {
  calib::BedGeometry g;
  g.die_diameter = 30e-3;
  g.confined = false;
  calib::BedOptions o = small_options();
  o.snapshots = 0;
  const calib::BedResult r = calib::run_bed_test(small_templates(), weak_material(), g, small_feed(4), o);
  REQUIRE(r.ok);
  CHECK(r.samples.back().strain >= 0.04);
  CHECK(r.product.total_kg() == Approx(r.bed_mass_kg).epsilon(1e-12));
}

TEST_CASE("bed target: t10 at an energy interpolates the analysis points", "[bed][target]") {
  std::vector<calib::BedEnergyPoint> c(3);
  c[0].specific_energy_J_kg = 0.0;
  c[0].t10_percent = 0.0;
  c[1].specific_energy_J_kg = 10.0;
  c[1].t10_percent = 4.0;
  c[2].specific_energy_J_kg = 30.0;
  c[2].t10_percent = 8.0;
  bool reached = false;
  CHECK(calib::t10_at_energy(c, 5.0, &reached) == Approx(2.0));
  CHECK(reached);
  CHECK(calib::t10_at_energy(c, 20.0) == Approx(6.0));
  CHECK(calib::t10_at_energy(c, 40.0, &reached) == Approx(8.0));
  CHECK_FALSE(reached);
}
