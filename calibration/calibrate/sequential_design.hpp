#pragma once
// Where to evaluate next: where the posterior still has weight and the emulators, not the
// measurements, limit what the posterior knows.
//
// Criterion at a candidate u (weighted emulator variance; cf. Kennedy & O'Hagan 2001 and the
// posterior-weighted variance criteria of Bect et al. 2012, Stat. Comput. 22):
//   a(u) = w(u) sum_k sigma^2_k,emulator(u) / (s_k^2 + sigma^2_k,batch(u)),
//   w(u) = exp(ln L(u) - max over candidates of ln L)   (posterior_sampler.hpp's likelihood)
// Each term compares the emulator's variance with the variance the data leave anyway: where
// it is small, another evaluation would not sharpen the posterior. Candidates are evenly spaced
// rows of the current posterior samples (where the weight is) plus a random Latin hypercube of
// the box (so that a mode the emulators do not yet see can be found). Several points are
// chosen greedily: after each choice every emulator is conditioned on a planned evaluation
// there with its planned noise (GpEmulator::conditioned_on: the variance it leaves does not
// depend on the value; the weights w stay those of the current emulators). Deterministic for
// a given seed.
#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "calibration/calibrate/posterior_sampler.hpp"

namespace bpmcal::calib {

struct SequentialDesignOptions {
  int points = 1;                      // evaluations to choose
  int posterior_candidates = 200;      // rows of the posterior samples taken as candidates (evenly spaced)
  int space_filling_candidates = 200;  // Latin hypercube candidates over the box
  double min_distance = 0.02;          // coded distance a chosen point keeps from the existing and the chosen ones
  std::uint64_t seed = 1;              // of the Latin hypercube
};

// Throws std::invalid_argument naming the field and the rule broken.
void validate(const SequentialDesignOptions& o);

struct SequentialDesign {
  Eigen::MatrixXd points;     // chosen points x d (coded), in the order chosen
  Eigen::VectorXd criterion;  // a(u) at each when it was chosen
  std::string message;        // why fewer than `points` were chosen, if so
};

// targets: the current emulators and measurements; posterior_u: current samples (rows, coded;
// may be empty); existing: the evaluated points (rows, coded); planned_noise_variance: one per
// target, the noise variance an evaluation is expected to carry (e.g. the mean of the
// bootstrap variances so far; units of each target squared).
SequentialDesign next_evaluations(const std::vector<TargetModel>& targets, const Eigen::MatrixXd& posterior_u,
                                  const Eigen::MatrixXd& existing, const Eigen::VectorXd& planned_noise_variance,
                                  const SequentialDesignOptions& o);

}  // namespace bpmcal::calib
