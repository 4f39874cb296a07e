#include <catch2/catch.hpp>
#include <cmath>

#include "calibration/labdata/breakage_detection.hpp"
#include "calibration/labdata/spb_synth.hpp"

using namespace bpmcal::calib;

namespace {

// A record from (displacement mm, force N) points at 50 Hz.
SpbRecord make(const std::vector<std::pair<double, double>>& pts) {
  SpbRecord r;
  r.id = "hand";
  for (std::size_t i = 0; i < pts.size(); ++i) {
    r.time_s.push_back(0.02 * static_cast<double>(i));
    r.displacement_m.push_back(pts[i].first * 1e-3);
    r.force_N.push_back(pts[i].second);
  }
  return r;
}

// Straight segments from (0 mm, 0 N), one sample every 0.01 mm: ramp(f0, f1, n) adds n samples
// rising (or falling) from just above f0 to f1.
struct Curve {
  std::vector<std::pair<double, double>> p{{0.0, 0.0}};
  double d = 0.0;
  void ramp(double f0, double f1, int n) {
    for (int i = 1; i <= n; ++i) p.push_back({d += 0.01, f0 + (f1 - f0) * i / n});
  }
};

struct ModeCase {
  const char* name;
  double p_crumbling, p_sequential;
};

}  // namespace

TEST_CASE("Detection recovers the generator's true breakage within 1 % in every mode", "[labdata]") {
  // 150 rocks per mode from the shipped generator settings (noise 2 N + 0.2 %, staircase,
  // relaxation): every broken rock's critical force within 1 %, its peak sample exact within
  // one sample, broken/unbroken and single/sequential right.
  for (const ModeCase mc : {ModeCase{"staircase, single fracture", 0.0, 0.0}, ModeCase{"local crumbling", 1.0, 0.0},
                            ModeCase{"sequential fracture", 0.0, 1.0}, ModeCase{"crumbling and sequential", 1.0, 1.0}}) {
    SECTION(mc.name) {
      SynthOptions o;
      o.seed = 1000 + static_cast<std::uint64_t>(mc.p_crumbling * 10 + mc.p_sequential * 20);
      o.p_crumbling = mc.p_crumbling;
      o.p_sequential = mc.p_sequential;
      int broken = 0, crumbled = 0, chipped = 0;
      for (int i = 0; i < 150; ++i) {
        SynthTruth t;
        const SpbRecord r = synth_record(o, i, 1.0, &t);
        const BreakageResult b = detect_breakage(r, DetectionOptions{}, r.height_m);
        INFO("rock " << i << " true Fc " << t.critical_force_N << " detected " << b.critical_force_N);
        REQUIRE(b.contact);
        REQUIRE(b.broken == t.broken);
        if (!t.broken) continue;
        ++broken;
        crumbled += t.crumbles > 0;
        chipped += t.chip;
        CHECK(std::fabs(b.critical_force_N - t.critical_force_N) <= 0.01 * t.critical_force_N);
        CHECK(b.peak_index == t.peak_index);
        CHECK(b.mode == t.mode);
        CHECK_FALSE(b.ambiguous);
      }
      CHECK(broken > 130);
      if (mc.p_crumbling > 0) CHECK(crumbled > 100);  // crumbles below the threshold force are skipped
      if (mc.p_sequential > 0) CHECK(chipped > 130);
    }
  }
}

TEST_CASE("Detection on hand-made curves: peak, contact, height, ratios, work", "[labdata]") {
  // Linear loading F = 10 kN/mm * (d - 0.1 mm) from touch at 0.1 mm, break at 1.1 mm (10 kN),
  // then 300 N residual. Gap at the start 25.2 mm.
  std::vector<std::pair<double, double>> pts;
  for (int i = 0; i <= 110; ++i) {
    const double d = 0.01 * i;
    pts.push_back({d, std::max(0.0, 10000.0 * (d - 0.1))});
  }
  for (int i = 1; i <= 10; ++i) pts.push_back({1.1 + 0.01 * i, 300.0});
  SpbRecord r = make(pts);
  r.gap0_m = 25.2e-3;
  const BreakageResult b = detect_breakage(r, DetectionOptions{}, kNaN);
  REQUIRE(b.broken);
  CHECK(b.critical_force_N == Approx(10000.0));
  CHECK(b.peak_index == 110);
  // Contact: first sample >= 50 N is d = 0.11 mm (100 N) -> height 25.2 - 0.11 = 25.09 mm.
  CHECK(b.contact_index == 11);
  CHECK(b.height_detected_m == Approx(25.09e-3));
  // Compression (1.1 - 0.11) / 25.09; secant (10000 - 100) N / 0.99 mm; work = triangle
  // 1/2 * 10 kN * 1 mm = 5 J (the trapezoid rule is exact on a piecewise-linear curve).
  CHECK(b.compression_at_break == Approx(0.99 / 25.09));
  CHECK(b.secant_stiffness_N_per_m == Approx(9900.0 / 0.99e-3));
  CHECK(b.work_to_break_J == Approx(5.0).epsilon(1e-9));
  CHECK(b.mode == "single");
  CHECK(b.confidence == Approx(1.0));
}

TEST_CASE("Detection: a chip above the main peak, unloading, two competing drops", "[labdata]") {
  SECTION("the main breakage is the largest qualifying drop, not a chip at the highest peak") {
    // Rise to 9 kN, chip to 6 kN (33 %), reload to 8 kN, main fracture to 400 N (95 %).
    Curve c;
    c.ramp(0, 9000, 50);
    c.ramp(6000, 8000, 30);
    c.ramp(400, 400, 10);
    const BreakageResult b = detect_breakage(make(c.p), DetectionOptions{}, 25e-3);
    REQUIRE(b.broken);
    CHECK(b.critical_force_N == Approx(8000.0));
    CHECK(b.mode == "sequential");
    // The chip sheds 9000 -> 6066.7 N (first reloading sample, a 33 % drop: below 35 %, so no
    // breakage), the main fracture 8000 -> 400 N.
    CHECK(b.confidence == Approx(1.0 - (9000.0 - (6000.0 + 2000.0 / 30)) / 7600.0).epsilon(1e-9));
  }
  SECTION("fragments reloaded a little after the fracture and falling to zero are not the breakage") {
    // Rise to 14 kN, fracture to 1.46 kN (90 %), fragments reloaded to 2 kN (a rise above the
    // 240 N hysteresis), then fall to 0 (100 %): the breakage is the 14 kN fracture, whose drop
    // is the smaller relative one.
    Curve c;
    c.ramp(0, 14000, 60);
    c.ramp(1400, 2000, 10);
    c.ramp(0, 0, 5);
    const BreakageResult b = detect_breakage(make(c.p), DetectionOptions{}, 25e-3);
    REQUIRE(b.broken);
    CHECK(b.critical_force_N == Approx(14000.0));
    CHECK(b.peak_index == 60);
    CHECK(b.mode == "single");
    // The after-shock sheds 2000 N against the fracture's 14000 - 1460 N.
    CHECK(b.confidence == Approx(1.0 - 2000.0 / (14000.0 - 1460.0)).epsilon(1e-9));
    CHECK_FALSE(b.ambiguous);
  }
  SECTION("a chip that the rock is reloaded past is not the main breakage (thesis 5.1)") {
    // Rise to 5 kN, a corner chips off to 1.5 kN (70 %, shedding 3.5 kN), reload to 6 kN, main
    // fracture to 3.6 kN (40 %, shedding only 2.4 kN). The chip sheds more, but the rock later
    // carries more than the chip's peak, so the chip was not its main breakage.
    Curve c;
    c.ramp(0, 5000, 50);
    c.ramp(1500, 6000, 45);
    c.ramp(3600, 3600, 5);
    const BreakageResult b = detect_breakage(make(c.p), DetectionOptions{}, 25e-3);
    REQUIRE(b.broken);
    CHECK(b.critical_force_N == Approx(6000.0));
    CHECK(b.peak_index == 95);
    CHECK(b.mode == "sequential");
    // The rule before (the most force shed among drops of 35 % or more) took the chip.
    DetectionOptions old;
    old.reloaded_is_chip = false;
    CHECK(detect_breakage(make(c.p), old, 25e-3).critical_force_N == Approx(5000.0));
  }
  SECTION("a rock reloaded past its only large drop is unbroken: censored at its highest force") {
    // Chip 2 kN -> 1 kN (50 %), then the rock carries 7 kN at the end of the record with only a
    // 25 % drop on the way: as the lab reads it, not broken within the compression limit.
    Curve c;
    c.ramp(0, 2000, 20);
    c.ramp(1000, 6000, 40);
    c.ramp(4500, 7000, 20);
    const BreakageResult b = detect_breakage(make(c.p), DetectionOptions{}, 25e-3);
    CHECK_FALSE(b.broken);
    CHECK(b.mode == "unbroken");
    CHECK(b.critical_force_N == Approx(7000.0));
    // A reload that stays within the hysteresis of the chip's peak (noise) does not clear it.
    Curve n;
    n.ramp(0, 5000, 50);
    n.ramp(1500, 5100, 40);  // 5100 < 5000 + 30 + 1.5 % of 5000 = 5105 N
    n.ramp(5100, 5100, 5);
    const BreakageResult bn = detect_breakage(make(n.p), DetectionOptions{}, 25e-3);
    REQUIRE(bn.broken);
    CHECK(bn.critical_force_N == Approx(5000.0));
  }
  SECTION("unloading by the operator is no breakage: censored at the highest force") {
    std::vector<std::pair<double, double>> p;
    for (int i = 0; i <= 100; ++i) p.push_back({0.025 * i, 50.0 * i});            // to 5 kN at 2.5 mm
    for (int i = 1; i <= 50; ++i) p.push_back({2.5 - 0.05 * i, 5000.0 - 100.0 * i});  // plate goes back
    const BreakageResult b = detect_breakage(make(p), DetectionOptions{}, 25e-3);
    CHECK_FALSE(b.broken);
    CHECK(b.mode == "unbroken");
    CHECK(b.critical_force_N == Approx(5000.0));
  }
  SECTION("two drops of about the same size are flagged ambiguous") {
    Curve c;
    c.ramp(0, 6000, 40);
    c.ramp(2400, 7000, 40);  // 60 % drop shedding 6000 - 2515 N (first reloading sample), then
    c.ramp(2900, 2900, 5);   // 58.6 % drop shedding 4100 N: the main breakage
    const BreakageResult b = detect_breakage(make(c.p), DetectionOptions{}, 25e-3);
    REQUIRE(b.broken);
    CHECK(b.critical_force_N == Approx(7000.0));
    CHECK(b.ambiguous);
    CHECK(b.confidence == Approx(1.0 - (6000.0 - 2515.0) / 4100.0).epsilon(1e-9));
  }
  SECTION("no contact") {
    const BreakageResult b = detect_breakage(make({{0, 1}, {0.1, 20}, {0.2, 49.9}}), DetectionOptions{}, 25e-3);
    CHECK_FALSE(b.contact);
  }
}
