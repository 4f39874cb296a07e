// The virtual SPB test: an exact breakage force, fragments, determinism, the lab record it emits,
// and the batch's independence of thread count.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "calibration/labdata/breakage_detection.hpp"
#include "calibration/labdata/dataset_checks.hpp"
#include "calibration/protocols/cluster_source.hpp"
#include "calibration/protocols/spb_batch.hpp"
#include "calibration/protocols/spb_protocol.hpp"

using namespace bpmcal;
using namespace bpmcal::calib;
using engine::Vec3;

namespace {

// Frictionless contacts everywhere: forces act along the centre lines only.
SpbMaterial frictionless() {
  SpbMaterial m;
  m.rock_rock = {0.0, 0.2, 0.0};
  m.rock_steel = {0.0, 0.25, 0.0};
  return m;
}

// A small bonded ball of 55 equal spheres (FCC, nearest neighbours touching).
ClusterTemplate small_ball() { return fcc_ball(1e-3, 4.2e-3); }

SpbOptions fast_options() {
  SpbOptions o;
  o.press.speed = 0.5;  // fast: these tests check bookkeeping, not quasi-static strength
  return o;
}

SpbMaterial weak_bonds() {
  SpbMaterial m;
  m.formation.sigma_c = engine::StrengthDistribution::constant_value(2e6);
  m.formation.tau_c = engine::StrengthDistribution::constant_value(2e6);
  return m;
}

}  // namespace

TEST_CASE("spb: a bonded pair wedged apart by a third sphere breaks at 2 sigma_c A / tan 30 deg") {
  // Spheres A and B (radius r) lie on the bottom plate, touching and bonded; C rests above them,
  // 10 % clear of both (not bonded), under the top plate. With frictionless contacts the plate
  // force F on C splits into two contact forces along the 30 deg lines C-A and C-B, whose
  // horizontal parts pull the bond: T = (F / 2) tan 30 deg. The bond breaks in pure tension at
  // T = sigma_c pi R_b^2 (thesis Eq. 17, R_b = r), so F_break = 2 sigma_c pi r^2 / tan 30 deg.
  const double r = 5e-3, sigma_c = 10e6;
  ClusterTemplate t;
  t.name = "wedge";
  t.positions = {Vec3(-r, 0, 0), Vec3(r, 0, 0), Vec3(0, 0, std::sqrt(2.2 * 2.2 - 1.0) * r)};
  t.radii = {r, r, r};
  SpbMaterial m = frictionless();
  // Stiff spheres: at Table 6's soft shear modulus the Hertz overlaps at kN loads (~0.8 mm here)
  // would tilt the contact lines by 3 deg; at 5e11 Pa they are ~10 um and tilt them by 0.03 deg.
  m.rock.shear_modulus = 5e11;
  m.formation.sigma_c = engine::StrengthDistribution::constant_value(sigma_c);
  m.formation.tau_c = engine::StrengthDistribution::constant_value(1e15);  // shear cannot break it
  SpbOptions o;
  o.press.speed = 0.02;
  o.press.samples = 20000;
  REQUIRE(validate_template(t, m, o).empty());
  const SpbResult res = run_spb_test(t, m, o, {});
  REQUIRE(res.bonds == 1);
  REQUIRE(res.press.ok);
  CHECK(res.press.stop_reason == "broken");
  REQUIRE(res.breaks.size() == 1);
  CHECK(res.breaks[0].mode == engine::BreakMode::tension);
  const double expected = 2.0 * sigma_c * std::numbers::pi * r * r / std::tan(std::numbers::pi / 6.0);
  // 1 %: the contact angle moves by the Hertz overlaps and the bond stretch (both ~1e-3 r).
  CHECK(res.press.peak_force_N == Approx(expected).epsilon(0.01));
  // After the break C slides between A and B: the pieces are three single spheres.
  CHECK(res.fragments.fragments.size() == 3);
}

TEST_CASE("spb: unbreakable bonds keep one fragment and weak bonds break the rock into several") {
  const ClusterTemplate t = small_ball();
  REQUIRE(t.size() > 40);
  SpbMaterial strong;
  strong.formation.sigma_c = engine::StrengthDistribution::constant_value(1e15);
  strong.formation.tau_c = engine::StrengthDistribution::constant_value(1e15);
  SpbOptions o = fast_options();
  o.press.compression_limit = 0.03;
  const SpbResult a = run_spb_test(t, strong, o, {});
  REQUIRE(a.press.ok);
  std::size_t touching = 0;  // nearest-neighbour pairs of the lattice, counted directly
  for (std::size_t i = 0; i < t.size(); ++i)
    for (std::size_t j = i + 1; j < t.size(); ++j) touching += (t.positions[i] - t.positions[j]).norm() < 2.01e-3 ? 1 : 0;
  CHECK(a.bonds == touching);
  CHECK(a.broken_bonds == 0);
  CHECK(a.fragments.fragments.size() == 1);
  CHECK(a.press.stop_reason == "compression limit");
  CHECK(a.fragments.largest_mass_fraction == Approx(1.0));

  const SpbResult b = run_spb_test(t, weak_bonds(), fast_options(), {});
  REQUIRE(b.press.ok);
  CHECK(b.broken_bonds > 0);
  CHECK(b.fragments.fragments.size() > 1);
  CHECK(b.fragments.largest_mass_fraction < 1.0);
  double mass = 0.0;
  for (const auto& f : b.fragments.fragments) mass += f.mass;
  CHECK(mass == Approx(b.mass_kg).epsilon(1e-12));  // progeny conserve the rock's mass
}

TEST_CASE("spb: the same test twice is bit-identical and another seed changes it") {
  const ClusterTemplate t = small_ball();
  SpbMaterial m = weak_bonds();
  m.formation.sigma_c = engine::StrengthDistribution::weibull_dist(3.0, 2.5e6);  // seed matters
  SpbPlacement p;
  p.rotation = uniform_rotation(0.3, 0.6, 0.1);
  p.strength_seed = 11;
  SpbOptions o = fast_options();
  o.press.compression_limit = 0.04;
  const SpbResult a = run_spb_test(t, m, o, p);
  const SpbResult b = run_spb_test(t, m, o, p);
  REQUIRE(a.record.size() > 10);
  CHECK(a.record.force_N == b.record.force_N);
  CHECK(a.record.displacement_m == b.record.displacement_m);
  CHECK(a.record.time_s == b.record.time_s);
  CHECK(a.broken_bonds == b.broken_bonds);
  p.strength_seed = 12;
  const SpbResult c = run_spb_test(t, m, o, p);
  CHECK(c.record.force_N != a.record.force_N);
}

TEST_CASE("spb: the record passes labdata's checks and its critical force is the peak before the main drop") {
  const SpbResult r = run_spb_test(small_ball(), weak_bonds(), fast_options(), {});
  REQUIRE(r.press.stop_reason == "broken");
  Dataset ds;
  ds.info.contact_threshold_N = 50.0;
  ds.info.compression_limit = 0.10;
  SpbRecord rec = r.record;
  rec.id = "t1";
  ds.records.push_back(rec);
  AnalysisOptions ao = analysis_options_for(ds.info);
  const DatasetAnalysis an = analyse_dataset(ds, ao);
  CHECK(an.errors == 0);
  REQUIRE(an.records.size() == 1);
  const BreakageResult& b = an.records[0].breakage;
  REQUIRE(b.contact);
  CHECK(b.broken);
  // The record states the height the press measured; the detection finds the same sample.
  CHECK(b.height_detected_m == Approx(r.record.height_m).epsilon(1e-12));
  // The peak plate force before the main drop, from the record's own samples: the running
  // maximum until the force first falls below half of it.
  double peak = 0.0;
  for (std::size_t k = b.contact_index; k < rec.size(); ++k) {
    peak = std::max(peak, rec.force_N[k]);
    if (peak > 100.0 && rec.force_N[k] < 0.5 * peak) break;
  }
  const double h = ao.detection.hysteresis_N + ao.detection.hysteresis_rel * peak;
  CHECK(b.critical_force_N <= peak);
  CHECK(b.critical_force_N >= peak - h);  // labdata's rule: last sample within h of the peak
  CHECK(peak == Approx(r.press.peak_force_N).epsilon(0.05));  // samples vs every step
}

TEST_CASE("slow: spb batch: common random numbers and 1 vs 2 threads give identical results") {
  BatchPlan plan;
  plan.templates = {small_ball(), fcc_ball(1e-3, 3.6e-3)};
  plan.tests = 4;
  plan.seed = 5;
  plan.heights_m = {8e-3, 9e-3, 10e-3};
  const auto tests = plan_tests(plan);
  // Test k depends on (seed, k) only: a longer batch starts with the same tests.
  BatchPlan longer = plan;
  longer.tests = 7;
  const auto tests7 = plan_tests(longer);
  for (int k = 0; k < 4; ++k) {
    CHECK(tests7[k].template_index == tests[k].template_index);
    CHECK(tests7[k].placement.rotation.coeffs() == tests[k].placement.rotation.coeffs());
    CHECK(tests7[k].placement.height_m == tests[k].placement.height_m);
    CHECK(tests7[k].placement.strength_seed == tests[k].placement.strength_seed);
  }
  CHECK(tests[0].placement.rotation.coeffs() != tests[1].placement.rotation.coeffs());

  const SpbMaterial m = weak_bonds();
  SpbOptions o = fast_options();
  o.press.compression_limit = 0.04;
  const BatchResult one = run_batch(plan, m, o, 1);
  const BatchResult two = run_batch(plan, m, o, 2);
  REQUIRE(one.dataset.records.size() == 4);
  for (std::size_t k = 0; k < 4; ++k) {
    CHECK(one.dataset.records[k].force_N == two.dataset.records[k].force_N);
    CHECK(one.dataset.records[k].displacement_m == two.dataset.records[k].displacement_m);
    CHECK(one.results[k].broken_bonds == two.results[k].broken_bonds);
  }
  CHECK(batch_summary_json(one, plan, m, o) == batch_summary_json(two, plan, m, o));
  // The requested height is the envelope along the press axis: the initial plate gap.
  for (std::size_t k = 0; k < 4; ++k)
    CHECK(one.results[k].envelope_height_m == Approx(one.tests[k].placement.height_m).epsilon(1e-12));
}

TEST_CASE("spb: input validation names the problem") {
  SpbMaterial m;
  SpbOptions o;
  ClusterTemplate t;
  t.name = "bad";
  t.positions = {Vec3(0, 0, 0), Vec3(1.5e-3, 0, 0)};
  t.radii = {1e-3, 1e-3};  // overlap 0.5 mm = 50 % of the radius
  CHECK_THAT(validate_template(t, m, o), Catch::Contains("overlap by 50"));
  t.positions[1] = Vec3(2e-3, 0, 0);
  CHECK(validate_template(t, m, o).empty());
  m.formation.radius_multiplier = 1.5;
  CHECK_THAT(validate_template(t, m, o), Catch::Contains("multiplier"));
  m.formation.radius_mode = engine::BondFormationParams::RadiusMode::absolute;
  m.formation.radius_absolute = 2e-3;
  CHECK_THAT(validate_template(t, m, o), Catch::Contains("larger than the largest sphere"));
  // EDEM's absolute bonded-disk radius (thesis Table 6: 6.4 mm) is allowed on request only
  m.formation.radius_above_spheres = true;
  CHECK(validate_template(t, m, o).empty());
  m.formation.radius_mode = engine::BondFormationParams::RadiusMode::multiplier;
  CHECK(validate_template(t, m, o).empty());  // multiplier 1.5
  m.formation.radius_above_spheres = false;
  CHECK_THAT(validate_template(t, m, o), Catch::Contains("radius_above_spheres = true allows it"));
  o.press.compression_limit = 1.2;
  CHECK_THAT(validate(o), Catch::Contains("compression_limit"));
  o = SpbOptions{};
  o.blowup_speed = -1.0;
  CHECK_THAT(validate(o), Catch::Contains("blowup_speed = -1"));
  o.blowup_speed = 1000.0;
  CHECK(validate(o).empty());
}

TEST_CASE("spb: the rock's mass is its envelope's where the template states one, at the placed size") {
  // The lab weighs the whole rock; the spheres fill only part of its envelope (thesis 8, future
  // work 3). Independent truths: density x sphere volumes, and density x envelope x scale^3.
  ClusterTemplate t = small_ball();
  SpbMaterial m = weak_bonds();
  SpbOptions o = fast_options();
  o.mass_scale = 10.0;  // the reported mass is the unscaled rock's
  o.press.compression_limit = 0.002;
  const double rho = m.rock.density;
  const SpbResult spheres = run_spb_test(t, m, o, {});
  CHECK(spheres.mass_kg == Approx(rho * t.solid_volume()).epsilon(1e-12));
  t.envelope_volume = 1.5 * t.solid_volume();
  SpbPlacement p;
  p.height_m = 12e-3;  // the ball is under 11 mm high: scaled up
  const SpbResult envelope = run_spb_test(t, m, o, p);
  const double s = envelope.scale;
  CHECK(s > 1.0);
  CHECK(envelope.mass_kg == Approx(rho * 1.5 * t.solid_volume() * s * s * s).epsilon(1e-12));
}
