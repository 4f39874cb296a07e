// The screening decision's bootstrap over the rocks, on hand-made runs of a 2^3 design whose
// effects are known exactly (no simulation).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "calibration/calibrate/screening.hpp"
#include "doe/fractional_factorial.hpp"

using namespace bpmcal;
using namespace bpmcal::calib;

namespace {

// Rock t's outcome at coded levels (a, b, c). Factor A scales every strength by e^(0.5 a), so its
// effect on ln(mean strength) is exactly 1 in every resample. Factor B moves rock t's strength
// and compression by +-8 % with signs s_t, u_t (+1 on half the rocks, -1 on the other half): on
// all the rocks the signs cancel, on a resample they do not, so whether B passes the threshold
// depends on the rocks drawn, less often the more rocks there are (its effect shrinks as
// 1 / sqrt(n)). Factor C changes nothing: its runs are the same rocks with the same outcomes,
// and its effect is 0 in every resample.
TestOutcome rock(int t, double a, double b) {
  const double s = (t % 2 == 0) ? 1.0 : -1.0;
  const double u = ((t / 2) % 2 == 0) ? 1.0 : -1.0;
  const double g = 0.6180339887498949 * t;
  const double r = 0.8 + 0.4 * (g - std::floor(g));  // rock-to-rock spread, every rock its own
  TestOutcome o;
  o.valid = true;
  o.broken = true;
  o.height_m = 0.025;
  o.strength_Pa = 10e6 * std::exp(0.5 * a) * (1.0 + 0.08 * b * s) * r;
  o.critical_force_N = o.strength_Pa;
  o.compression_at_break = 0.04 * (1.0 + 0.08 * b * u) * r;
  o.secant_stiffness_N_per_m = 5e6;
  return o;
}

struct Setup {
  doe::Design design = doe::fractional_factorial(3, {});
  std::vector<EvaluationResult> runs;
  StrengthSample measured;
  CalibrationSpec spec;
  Setup(int rocks) {
    for (int i = 0; i < design.runs(); ++i) {
      EvaluationResult e;
      for (int t = 0; t < rocks; ++t) e.outcomes.push_back(rock(t, design.coded(i, 0), design.coded(i, 1)));
      runs.push_back(e);
    }
    std::vector<TestOutcome> lab;
    for (int t = 0; t < rocks; ++t) lab.push_back(rock(t, 0.0, 0.0));
    measured = sample_of(lab);
    spec.targets = {{TargetKind::mean_strength, 1.0}, {TargetKind::median_compression, 1.0}};
    spec.screening.min_effect = 0.02;
  }
};

}  // namespace

TEST_CASE("screening bootstrap: a real effect is always chosen, no effect never, a rock-borne one sometimes") {
  Setup s(40);
  const std::vector<double> f = screening_bootstrap(s.design, s.runs, s.measured, s.spec, 200, 17);
  REQUIRE(f.size() == 3);
  CHECK(f[0] == 1.0);  // A: effect 1 on ln(mean strength) in every resample
  CHECK(f[2] == 0.0);  // C: no effect at all
  // B: its part not explained by A is its effect on ln(median compression), of the order of
  // 0.16 / sqrt(40) = 0.025 against the threshold 0.02: neither always nor never.
  INFO("B chosen in " << f[1]);
  CHECK(f[1] > 0.2);
  CHECK(f[1] < 0.9);
  // The same seed gives the same fractions; the resamples are the fraction's only randomness.
  CHECK(screening_bootstrap(s.design, s.runs, s.measured, s.spec, 200, 17) == f);
  // With all the rocks of the original sample (each once) B's signs cancel exactly: the
  // decision on the plan's own rocks fixes B, which the bootstrap says is a coin flip.
  CHECK(screening_bootstrap(s.design, s.runs, s.measured, s.spec, 0, 17) == std::vector<double>(3, 0.0));
}

TEST_CASE("screening bootstrap: more rocks make the rock-borne effect rarer") {
  // B's effect shrinks as 1 / sqrt(n): 16 times the rocks, a quarter of the effect.
  Setup small(40), big(640);
  const std::vector<double> fs = screening_bootstrap(small.design, small.runs, small.measured, small.spec, 200, 17);
  const std::vector<double> f = screening_bootstrap(big.design, big.runs, big.measured, big.spec, 200, 17);
  CHECK(f[0] == 1.0);
  INFO("B chosen in " << fs[1] << " with 40 rocks, " << f[1] << " with 640");
  CHECK(f[1] < 0.25 * fs[1]);
  CHECK(f[2] == 0.0);
}

TEST_CASE("screening bootstrap: the sets it chose agree with the per-parameter fractions") {
  Setup s(40);
  std::vector<std::pair<std::vector<int>, int>> sets;
  const std::vector<double> f = screening_bootstrap(s.design, s.runs, s.measured, s.spec, 200, 17, &sets);
  // A is always chosen, C never: the sets are {A} and {A, B}, the more frequent first, and the
  // share of {A, B} is B's fraction.
  REQUIRE(sets.size() == 2);
  CHECK(sets[0].second >= sets[1].second);
  CHECK(sets[0].second + sets[1].second == 200);
  for (const auto& [set, n] : sets) {
    CHECK(set.front() == 0);
    if (set.size() == 2) {
      CHECK(set[1] == 1);
      CHECK(static_cast<double>(n) / 200 == f[1]);
    } else {
      CHECK(set.size() == 1);
    }
  }
}

TEST_CASE("screening for another model: its active set, unexplained effects and dependence") {
  // Three parameters, the screening's model {A} and another {A, B}, on a hand-made weighted
  // effects matrix (the subset-selection test's columns 0, 1 and 2).
  CalibrationSpec spec;
  for (const char* n : {"a", "b", "c"}) {
    CalibParameter p;
    p.name = n;
    p.factor = {n, 1.0, 3.0, "-", doe::Scale::linear, 2};
    spec.parameters.push_back(p);
  }
  ScreeningResult s;
  s.ran = true;
  s.weighted = Eigen::MatrixXd(3, 3);
  s.weighted << 2.0, 1.0, 0.1,
                0.0, 0.0, 0.4,
                0.0, 0.03, 0.0;
  s.active = {true, false, false};
  s.total_effect = {2.0, std::sqrt(1.0009), std::sqrt(0.17)};
  s.unique_effect = s.total_effect;
  s.reason.assign(3, "");
  s.bootstrap_resamples = 200;
  s.models = {{true, false, false}, {true, true, false}};
  s.model_fraction = {0.6, 0.3};
  const ScreeningResult m = screening_for_model(s, 1, spec);
  CHECK(m.active == std::vector<bool>{true, true, false});
  // B with A chosen: only its 0.03 along the third response is its own; A with B chosen: the
  // part of (2, 0, 0) orthogonal to (1, 0, 0.03).
  CHECK(m.unique_effect[1] == Approx(0.03));
  const double along = 2.0 / std::sqrt(1.0009);
  CHECK(m.unique_effect[0] == Approx(std::sqrt(4.0 - along * along)));
  // C, fixed: A and B absorb its (0.1, 0.4, 0) only along the first response (A's column alone
  // there, B's 0.03 held at zero by the third): A moves by -0.05, B not at all.
  CHECK(m.dependence[0][2] == Approx(-0.05));
  CHECK(m.dependence[1][2] == Approx(0.0).margin(1e-12));
  CHECK(m.dependence[2][2] == 0.0);
  CHECK(m.reason[1].find("active in the bootstrap's other model {a, b} (chosen in 30 % of 200 resamples)") == 0);
  CHECK(m.reason[2].find("fixed at the centre 2 - in the bootstrap's other model") == 0);
  // Model 0 is the screening result itself.
  CHECK(screening_for_model(s, 0, spec).active == s.active);
}
