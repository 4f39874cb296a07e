// The generator's curve model 2 (seating, contact crumbling, damaged reloading, pump pauses;
// thesis 2.3, 5.1, Figure 39): the detection still finds every main breakage, the rocks keep
// their model-1 draws, and the curve features see the softer start.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "calibration/labdata/breakage_detection.hpp"
#include "calibration/labdata/curve_features.hpp"
#include "calibration/labdata/spb_synth.hpp"

using namespace bpmcal::calib;

TEST_CASE("Curve model 2: detection recovers the true breakage of every rock with every feature on", "[labdata][synth]") {
  SynthOptions o;
  o.curve_model = 2;
  o.seed = 2002;
  o.p_crumbling = 1.0;
  o.p_sequential = 1.0;
  o.p_contact_crumbling = 1.0;
  o.p_pause = 0.5;
  int broken = 0, contact = 0;
  for (int i = 0; i < 150; ++i) {
    SynthTruth t;
    const SpbRecord r = synth_record(o, i, 1.0, &t);
    const BreakageResult b = detect_breakage(r, DetectionOptions{}, r.height_m);
    INFO("rock " << i << " true Fc " << t.critical_force_N << " detected " << b.critical_force_N);
    REQUIRE(b.contact);
    REQUIRE(b.broken == t.broken);
    contact += t.contact_crumbles > 0;
    if (!t.broken) continue;
    ++broken;
    // 1 %, or 1.5 sd of the 2 N force noise for the few rocks below 300 N (one weaker than
    // 200 N is drawn at this seed), where 1 % lies within the noise.
    CHECK(std::fabs(b.critical_force_N - t.critical_force_N) <= std::max(0.01 * t.critical_force_N, 1.5 * o.noise_N));
    CHECK(b.peak_index == t.peak_index);
    // A chip from a peak below the detection's floor (twice the 50 N threshold) is contact
    // noise to the detection by design (breakage_detection.hpp, rule 3): the mode is checked
    // where the chip's lowest peak (chip_force_min of Fc) clears the floor twice over.
    if (o.chip_force_min * t.critical_force_N > 2.0 * 2.0 * o.contact_threshold_N) CHECK(b.mode == t.mode);
    CHECK_FALSE(b.ambiguous);
  }
  CHECK(broken > 120);
  CHECK(contact > 140);  // every rock draws contact crumbling; a few fracture before the level
}

TEST_CASE("Curve model 2 keeps each rock's model-1 height and mass and softens the start of its curve", "[labdata][synth]") {
  SynthOptions m1, m2;
  m2.curve_model = 2;
  double shape1 = 0.0, shape2 = 0.0;
  int n = 0;
  for (int i = 0; i < 60; ++i) {
    SynthTruth t1, t2;
    const SpbRecord a = synth_record(m1, i, 1.0, &t1);
    const SpbRecord b = synth_record(m2, i, 1.0, &t2);
    CHECK(a.height_m == b.height_m);
    CHECK(a.mass_kg == b.mass_kg);
    CHECK(t1.chip == t2.chip);
    if (!t1.broken || !t2.broken) continue;
    const DetectionOptions det;
    const CurveFeatures f1 = curve_features(a, detect_breakage(a, det, a.height_m), a.height_m, a.mass_kg, det);
    const CurveFeatures f2 = curve_features(b, detect_breakage(b, det, b.height_m), b.height_m, b.mass_kg, det);
    REQUIRE(f1.ok);
    REQUIRE(f2.ok);
    shape1 += f1.shape[0];
    shape2 += f2.shape[0];
    ++n;
  }
  REQUIRE(n > 40);
  // Seating at 40 % of the stiffness at touch, fading over 1 % of D, and the contact crumbles
  // take force off the first quarter of the compression: F / Fc there falls by a sixth or so
  // (0.153 to 0.128 on the 116 rocks of the shipped seed).
  CHECK(shape2 / n < shape1 / n - 0.01);
}

TEST_CASE("Curve model 2 is spelled in the regeneration command; model 1 is not", "[labdata][synth]") {
  SynthOptions o;
  CHECK(synth_command(o, "x").find("--curve-model") == std::string::npos);
  o.curve_model = 2;
  CHECK(synth_command(o, "x").find(" --curve-model 2 ") != std::string::npos);
}
