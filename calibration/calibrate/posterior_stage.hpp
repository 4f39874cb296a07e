#pragma once
// The posterior of the free parameters given the lab's targets (docs/calibration.md,
// "Posterior"): what the calibration knows about the parameters, not only one set that fits.
//
// Every evaluation of the campaign (screening, fitting, refinement, validation: all of them
// vary the parameters over the coded box) gives each relative target as ln(achieved) with the
// standard error its own rocks give (the simulated half of TargetRow::se). One Gaussian process
// per target over all free parameters carries that error as per-point noise (gp_emulator.hpp);
// a few rounds of sequential design add evaluations where the posterior is still uncertain
// (sequential_design.hpp); an ensemble sampler then draws the posterior of the coded parameters
// under a uniform prior on the box with the likelihood of posterior_sampler.hpp: the measured
// ln target with its sampling error, the emulator's variance, and the batch's own sampling
// error once (common random numbers give every evaluation the same rocks, so that error is a
// shared offset, not noise that averages out). Distance targets (W1 of two samples) are left out
// of the likelihood: they have no measured value of their own to be Gaussian about, and the
// relative targets carry the same information.
//
// The anchor. That shared offset is the largest error left (the main job's 32 rocks: +-7.8 % on
// the mean strength, against the lab's +-4.1 %), and more rocks in every evaluation would
// multiply the campaign's cost. Instead the result is re-run once on fresh rocks (the anchor
// plan, ten times the plan's by default), which measure the target's level there without the
// batch's offset. Per target, with mu(u*) the emulator's ln target at the result u*, its latent
// variance g, the fresh rocks' ln target y_a with variance a, and the batch's error b^2 as the
// offset's prior (zero mean):
//   offset estimate  d = mu(u*) - y_a,  variance s^2 = g + a;
//   posterior        delta = d b^2 / (b^2 + s^2),  var delta = b^2 s^2 / (b^2 + s^2)
// (a normal prior times a normal measurement). The likelihood then compares the emulator with
// the measured ln target plus delta, and carries var delta once in place of b^2. This is the
// discrepancy idea of Kennedy & O'Hagan (2001, J. R. Stat. Soc. B 63) for the batch: the offset
// is taken as constant near the result, where the posterior's weight is.
//
// The lab's floor. The same posterior again with the emulators' means taken as exact and no
// batch term (TargetModel::emulator_variance = false): what infinitely many evaluations on
// infinitely many rocks would leave, the lab's own standard errors alone. Each named
// combination's best-known product over those samples is the narrowest the lab's data set
// allows: more design points or rocks per evaluation narrow the reported one towards it, and
// only more lab rocks below it.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "calibration/calibrate/evaluator.hpp"
#include "calibration/calibrate/posterior_summary.hpp"

namespace bpmcal::calib {

struct PosteriorStageOptions {
  bool enabled = true;
  int rounds = 8;            // sequential-design rounds before the final posterior
  int points_per_round = 6;  // evaluations added per round
  std::uint64_t seed = 1;    // of the sampler and the design's candidates
};

struct EmulatorFit {
  std::string target;
  int points = 0;               // evaluations it was fitted to
  double predicted_r2 = 0.0;    // leave-one-out (1 - PRESS / SS)
  // The same over the points that are not corners of the coded box (every coordinate at +-1,
  // the screening fraction's): leaving a corner out asks the others for an extrapolation beyond
  // all of them, which is not what the posterior asks of the emulator inside the box.
  int interior_points = 0;
  double interior_predicted_r2 = std::numeric_limits<double>::quiet_NaN();
  double independent_noise = 1.0;  // lambda: the fitted part of each evaluation's noise independent between them (-)
  bool ok = false;
  std::string message;
};

// The anchor's measurement of one target's batch offset (ln units).
struct AnchorOffset {
  std::string target;
  bool used = false;            // false: the fresh rocks gave no value; the batch's error stays
  double batch_ln = 0.0;        // mu(u*): the emulator at the result (the batch's rocks)
  double fresh_ln = 0.0, fresh_se_ln = 0.0;  // y_a and sqrt(a): the anchor's rocks
  double prior_se = 0.0;        // b: the batch's own error, the offset's prior sd
  double offset = 0.0, offset_se = 0.0;      // delta and its sd
};

struct PosteriorStageResult {
  bool ran = false;
  std::string message;          // why it did not run, or what to read with care
  std::vector<EmulatorFit> emulators;
  std::vector<std::string> targets;  // those in the likelihood, in row order of `information`
  PosteriorSummary summary;          // parameters in the spec's free order
  // The lab's floor (above): each of summary.combinations again over the floor's samples, same
  // order; empty when that sampler did not run.
  std::vector<ParameterCombination> floor;
  double floor_max_r_hat = std::numeric_limits<double>::quiet_NaN();  // that sampler's largest split R-hat
  TargetInformation information;
  int samples = 0;
  double acceptance_rate = 0.0, max_r_hat = 0.0;
  double min_ess = 0.0;              // the least effective sample size over the parameters
  Eigen::VectorXd r_hat, ess;        // per parameter (spec's free order)
  int added_evaluations = 0;
  int anchor_tests = 0;              // fresh rocks of the anchor; 0: not run
  std::vector<AnchorOffset> anchor;  // per target in the likelihood
};

// The offset's posterior of "The anchor" above from its pieces (ln units): the batch's ln target
// at the result (the emulator's mean) and the emulator's latent variance there, the fresh rocks'
// ln target and its standard error, and the batch's variance (the prior). Not `used` when a
// piece is not finite; then the offset is 0 with the prior's sd.
AnchorOffset batch_offset(const std::string& target, double batch_ln, double latent_variance, double fresh_ln,
                          double fresh_se_ln, double batch_variance);

// `at`: the calibration's result, where the anchor runs (null, or an empty anchor plan: none).
PosteriorStageResult run_posterior(Evaluator& ev, const CalibrationSpec& spec, const PosteriorStageOptions& o,
                                   const EvaluationResult* at = nullptr);

}  // namespace bpmcal::calib
