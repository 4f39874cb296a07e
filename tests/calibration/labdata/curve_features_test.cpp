// Curve features (calibration/labdata/curve_features.hpp) on curves whose answers are known in
// closed form: a Hertzian power law, a straight line, a line with two chips.
#include <catch2/catch.hpp>
#include <cmath>

#include "calibration/labdata/breakage_detection.hpp"
#include "calibration/labdata/curve_features.hpp"

#include <nlohmann/json.hpp>

using namespace bpmcal::calib;

namespace {

constexpr double kD = 0.025;     // (m) rock height
constexpr double kMass = 0.03;   // (kg)
constexpr double kFc = 10e3;     // (N)

// Contact at the first sample (threshold 0): the curves below start at zero force, so the
// features' origin is the curve's own origin.
DetectionOptions detection() {
  DetectionOptions o;
  o.contact_threshold_N = 0.0;
  return o;
}

void push(SpbRecord& r, double d, double F) {
  r.time_s.push_back(static_cast<double>(r.force_N.size()) * 0.01);
  r.displacement_m.push_back(d);
  r.force_N.push_back(F);
}

// The main fracture: a fall to 5 % of the last force, logged for a few samples.
void fracture(SpbRecord& r) {
  const double d = r.displacement_m.back(), F = r.force_N.back();
  for (int k = 1; k <= 5; ++k) push(r, d + k * 1e-6, 0.05 * F);
}

SpbRecord hertz_record(double c, double delta_c, int samples) {
  SpbRecord r;
  r.id = "hertz";
  r.mass_kg = kMass;
  for (int i = 0; i <= samples; ++i) {
    const double d = delta_c * i / samples;
    push(r, d, c * std::pow(d, 1.5));
  }
  fracture(r);
  return r;
}

CurveFeatures features_of(const SpbRecord& r) {
  const BreakageResult b = detect_breakage(r, detection(), kD);
  REQUIRE(b.broken);
  return curve_features(r, b, kD, r.mass_kg, detection());
}

}  // namespace

TEST_CASE("Hertzian curve F = c delta^1.5: secant 0.5 Fc / (0.5^(2/3) delta_c D), energy 2/5 c delta_c^2.5, shape p^1.5",
          "[labdata][curve]") {
  const double delta_c = 1e-3;
  const double c = kFc / std::pow(delta_c, 1.5);
  for (int samples : {2000, 20000}) {
    INFO("samples " << samples);
    const SpbRecord r = hertz_record(c, delta_c, samples);
    const CurveFeatures f = features_of(r);
    REQUIRE(f.ok);
    const double delta50 = delta_c * std::pow(0.5, 2.0 / 3.0);  // c delta50^1.5 = Fc / 2
    // Interpolation and trapezoid errors fall as 1 / samples^2: 1e-6 holds from 2000 samples.
    CHECK(f.secant_stiffness_Pa == Approx(0.5 * kFc / (delta50 * kD)).epsilon(1e-6));
    CHECK(f.work_to_break_J == Approx(0.4 * c * std::pow(delta_c, 2.5)).epsilon(1e-6));
    CHECK(f.specific_energy_J_per_kg == Approx(0.4 * c * std::pow(delta_c, 2.5) / kMass).epsilon(1e-6));
    CHECK(f.shape[0] == Approx(std::pow(0.25, 1.5)).epsilon(1e-6));
    CHECK(f.shape[1] == Approx(std::pow(0.5, 1.5)).epsilon(1e-6));
    CHECK(f.shape[2] == Approx(std::pow(0.75, 1.5)).epsilon(1e-6));
    // dF/ddelta = 1.5 F / delta: at F50 the tangent is 1.5 times the secant. The fit over the
    // +-10 % Fc band sees the curvature of delta^1.5, a bias of well under 1 %.
    CHECK(f.tangent_stiffness_Pa == Approx(1.5 * f.secant_stiffness_Pa).epsilon(0.01));
    CHECK(f.load_drops == 0);
    CHECK(f.largest_drop == 0.0);
  }
}

TEST_CASE("A linear curve has tangent stiffness equal to its secant stiffness k / D", "[labdata][curve]") {
  const double k = 8e6;  // (N/m)
  SpbRecord r;
  r.mass_kg = kMass;
  const int samples = 500;
  for (int i = 0; i <= samples; ++i) {
    const double d = (kFc / k) * i / samples;
    push(r, d, k * d);
  }
  fracture(r);
  const CurveFeatures f = features_of(r);
  CHECK(f.secant_stiffness_Pa == Approx(k / kD).epsilon(1e-9));
  CHECK(f.tangent_stiffness_Pa == Approx(k / kD).epsilon(1e-9));
  CHECK(f.shape[1] == Approx(0.5).epsilon(1e-9));
  CHECK(f.work_to_break_J == Approx(0.5 * kFc * kFc / k).epsilon(1e-9));
}

TEST_CASE("Two chips of 8 % and 15 % of Fc before the fracture count as two drops, largest 0.15; a 2 % dip does not count",
          "[labdata][curve]") {
  const double k = 8e6;  // (N/m)
  SpbRecord r;
  r.mass_kg = kMass;
  double d = 0.0;
  auto ramp = [&](double F0, double F1) {
    const int n = 200;
    for (int i = 0; i <= n; ++i) push(r, d + (F1 - F0) / k * i / n, F0 + (F1 - F0) * i / n);
    d += (F1 - F0) / k;
  };
  ramp(0.0, 2500.0);
  ramp(2300.0, 4000.0);    // a 200 N dip (2 % of Fc): a turning point of the filter, too small to count
  ramp(3200.0, 7000.0);    // chip: 800 N = 8 % of Fc
  ramp(5500.0, kFc);       // chip: 1500 N = 15 % of Fc, then reloading past it to the fracture
  fracture(r);
  const BreakageResult b = detect_breakage(r, detection(), kD);
  REQUIRE(b.broken);
  CHECK(b.critical_force_N == Approx(kFc));
  const CurveFeatures f = curve_features(r, b, kD, r.mass_kg, detection());
  CHECK(f.load_drops == 2);
  CHECK(f.largest_drop == Approx(0.15).epsilon(1e-9));
}

TEST_CASE("An unbroken record has no curve features", "[labdata][curve]") {
  SpbRecord r;
  for (int i = 0; i <= 100; ++i) push(r, 1e-5 * i, 50.0 * i);
  const BreakageResult b = detect_breakage(r, detection(), kD);
  REQUIRE_FALSE(b.broken);
  CHECK_FALSE(curve_features(r, b, kD, kMass, detection()).ok);
}

TEST_CASE("Least-squares slope of exact lines is their slope; no spread in x gives NaN", "[labdata][curve]") {
  CHECK(least_squares_slope({0, 1, 2, 3}, {1, 3, 5, 7}) == Approx(2.0));
  CHECK(std::isnan(least_squares_slope({1, 1, 1}, {1, 2, 3})));
}

TEST_CASE("Bootstrap standard error of a mean is sd / sqrt(n) and the summary is deterministic", "[labdata][curve]") {
  std::vector<CurveFeatures> fs;
  const int n = 40;
  for (int i = 0; i < n; ++i) {
    CurveFeatures c;
    c.ok = true;
    c.secant_stiffness_Pa = 1e8 * (1 + i);  // 1..40 x 1e8
    c.load_drops = i % 2;
    fs.push_back(c);
  }
  fs.push_back(CurveFeatures{});  // not ok: left out
  const CurveFeatureSummary s = summarize_curve_features(fs);
  CHECK(s.rocks == n);
  CHECK(s.secant_stiffness_Pa.n == n);
  CHECK(s.secant_stiffness_Pa.mean == Approx(20.5e8));
  CHECK(s.secant_stiffness_Pa.median == Approx(20.5e8));
  // The bootstrap estimates the plug-in error sd_pop / sqrt(n), sd_pop^2 = (n^2 - 1) / 12 for
  // 1..n; 1000 resamples leave it a relative error of about 1 / sqrt(2000) = 2 %: tolerance 8 %.
  const double se = 1e8 * std::sqrt((n * n - 1) / 12.0) / std::sqrt(n);
  CHECK(s.secant_stiffness_Pa.mean_se == Approx(se).epsilon(0.08));
  CHECK(s.load_drops.mean == Approx(0.5));
  CHECK(std::isnan(s.tangent_stiffness_Pa.mean));  // no finite values
  const CurveFeatureSummary again = summarize_curve_features(fs);
  CHECK(again.secant_stiffness_Pa.mean_se == s.secant_stiffness_Pa.mean_se);
  CHECK(again.load_drops.median_se == s.load_drops.median_se);
}

TEST_CASE("The curve-feature JSON section names its units and writes a missing value as null", "[labdata][curve]") {
  std::vector<CurveFeatures> fs(5);
  for (int i = 0; i < 5; ++i) {
    fs[static_cast<std::size_t>(i)].ok = true;
    fs[static_cast<std::size_t>(i)].specific_energy_J_per_kg = 100.0 + i;
  }
  const nlohmann::ordered_json j = curve_features_json(summarize_curve_features(fs));
  CHECK(j.at("rocks") == 5);
  CHECK(j.at("bootstrap").at("resamples") == 1000);
  CHECK(j.at("specific_energy_J_per_kg").at("median").get<double>() == Approx(102.0));
  CHECK(j.at("secant_stiffness_Pa").at("mean").is_null());  // no finite stiffness
  REQUIRE(j.at("shape").size() == 3);
  CHECK(j.at("shape")[1].at("compression_over_critical").get<double>() == 0.5);
  CHECK(j.at("load_drops_per_rock").at("mean").get<double>() == 0.0);
}
