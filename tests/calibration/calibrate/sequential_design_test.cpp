// The sequential design on a 1-D emulator whose gaps are known: it goes to the gap where the
// posterior is, to the widest gap when the data say nothing, and never twice to one place.
#include <catch2/catch.hpp>
#include <cmath>

#include "calibration/calibrate/sequential_design.hpp"

using namespace bpmcal::calib;

namespace {

// f(u) = u evaluated at -1, -0.8, ..., 0 and at 1: the gap (0, 1) is where the emulator is unsure.
GpEmulator gapped_emulator() {
  GpData d;
  d.u.resize(7, 1);
  for (int i = 0; i < 6; ++i) d.u(i, 0) = -1.0 + 0.2 * i;
  d.u(6, 0) = 1.0;
  d.y = d.u.col(0);
  d.noise_variance = Eigen::VectorXd::Constant(7, 1e-4);
  GpHyperparameters h;
  h.log_length = Eigen::VectorXd::Constant(1, std::log(0.3));
  h.log_signal_variance = std::log(0.05);
  GpOptions o;
  o.mean = GpMean::constant;
  return make_gp_emulator(d, o, h);
}

}  // namespace

TEST_CASE("sequential design: with vague data the next point is the middle of the widest gap") {
  const GpEmulator e = gapped_emulator();
  REQUIRE(e.ok());
  const std::vector<TargetModel> t = {{&e, 0.0, 10.0, {}}};  // se 10: the posterior is the prior
  SequentialDesignOptions o;
  o.space_filling_candidates = 400;
  const SequentialDesign s = next_evaluations(t, Eigen::MatrixXd(), e.data().u, Eigen::VectorXd::Constant(1, 1e-4), o);
  REQUIRE(s.points.rows() == 1);
  CHECK(s.points(0, 0) == Approx(0.5).margin(0.05));
}

TEST_CASE("sequential design: with sharp data the next points go where the posterior is, spaced, the criterion falling") {
  const GpEmulator e = gapped_emulator();
  // Measured 0.75 +- 0.02: the posterior sits near u = 0.75, between the gap's middle and its end.
  const std::vector<TargetModel> t = {{&e, 0.75, 0.02, {}}};
  Eigen::MatrixXd post(100, 1);
  for (int i = 0; i < 100; ++i) post(i, 0) = 0.65 + 0.2 * i / 99.0;
  SequentialDesignOptions o;
  o.points = 3;
  o.min_distance = 0.02;
  const SequentialDesign s = next_evaluations(t, post, e.data().u, Eigen::VectorXd::Constant(1, 1e-4), o);
  REQUIRE(s.points.rows() == 3);
  CHECK(std::abs(s.points(0, 0) - 0.75) < 0.15);
  for (int p = 0; p < 3; ++p) {
    CHECK(s.points(p, 0) > 0.45);  // all in the posterior's part of the gap, none at the old points
    for (int q = 0; q < p; ++q) CHECK(std::abs(s.points(p, 0) - s.points(q, 0)) >= 0.02);
    // Conditioning only lowers variances and the weights stay: the greedy maximum cannot rise.
    if (p > 0) CHECK(s.criterion(p) <= s.criterion(p - 1));
  }
  // Deterministic.
  const SequentialDesign s2 = next_evaluations(t, post, e.data().u, Eigen::VectorXd::Constant(1, 1e-4), o);
  CHECK(s2.points == s.points);
}
