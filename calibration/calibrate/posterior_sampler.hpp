#pragma once
// The posterior of the coded parameters given the measured targets, the emulators' predictions
// and the virtual batches' noise, sampled by an affine-invariant ensemble (Goodman & Weare
// 2010, "Ensemble samplers with affine invariance", Comm. App. Math. Comp. Sci. 5).
//
// Likelihood of u (coded, in the box [-1, 1]^d), target k measured as y_k with standard error s_k:
//   ln L(u) = -1/2 sum_k (y_k - mu_k(u))^2 / v_k(u) - 1/2 sum_k ln(2 pi v_k(u)),
//   v_k(u)  = s_k^2 + sigma^2_k,emulator(u) + sigma^2_k,batch(u)
// mu_k, sigma^2_k,emulator: the GP's mean and latent variance (gp_emulator.hpp). The batch
// term is there because with common random numbers every evaluation runs the same rocks: the
// emulator learns the function of that plan's rocks, which differs from the infinite-batch
// model by an offset of the order of one batch's standard error, common to all evaluations and
// invisible in their scatter. Set it to zero when the evaluations' noise is independent.
//
// The sampler: `chains` independent ensembles of `walkers` walkers, each ensemble with its own
// Rng (seed + chain index), each walker updated in turn by the stretch move against
// the current positions of the others: Y = X_j + z (X_k - X_j), z from g(z) ~ 1/sqrt(z) on
// [1/a, a], accepted with probability min(1, z^(d-1) p(Y)/p(X_k)) (Goodman & Weare 2010;
// as numbered in Foreman-Mackey et al. 2013, PASP 125, "emcee", eqs. 7, 10, 9), or, with
// probability de_fraction, by a differential-evolution move (SamplerOptions says which). Walkers
// start at the best points of a per-chain uniform candidate set; half-way through burn-in,
// walkers stranded far below the best are moved onto the others (reset_stranded in the source
// says why and how far).
// Diagnostics treat each walker as a sequence: split R-hat (Gelman et al. 2013, "Bayesian
// Data Analysis", 3rd ed., section 11.4, eqs. 11.3-11.4) and the effective sample size from
// the variogram with Geyer's initial positive sequence
// (BDA3 eqs. 11.7-11.8). The mode: NLopt BOBYQA from the best sample. Deterministic per seed.
#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "calibration/calibrate/gp_emulator.hpp"

namespace bpmcal::calib {

// ln density (up to a constant) at coded u; -infinity where the density is zero.
using LogDensity = std::function<double(const Eigen::VectorXd& u)>;

struct TargetModel {
  const GpEmulator* emulator = nullptr;  // mu_k(u), sigma^2_k,emulator(u); not owned
  double measured = 0.0;                 // y_k (units of the target)
  double measured_se = 0.0;              // s_k (units of the target), > 0
  // sigma^2_k,batch(u) (units of the target squared); empty: 0.
  std::function<double(const Eigen::VectorXd& u)> batch_variance;
  // false: mu_k taken as exact (sigma^2_k,emulator = 0). With an empty batch_variance too, only
  // the lab's own error s_k is left: the posterior that infinitely many evaluations of infinitely
  // many rocks would give, the floor that the lab's data set (posterior_stage.hpp, "The lab's floor").
  bool emulator_variance = true;
};

// ln L(u) above; -infinity outside [-1, 1]^d.
double calibration_log_likelihood(const std::vector<TargetModel>& targets, const Eigen::VectorXd& u);
// ln L(u) + ln prior(u); an empty log_prior is uniform on the box.
LogDensity calibration_log_posterior(std::vector<TargetModel> targets, LogDensity log_prior = {});

struct SamplerOptions {
  int walkers = 24;          // per ensemble; even and >= 2 d + 2
  int chains = 3;            // independent ensembles (seeds seed, seed + 1, ...)
  int burn_in = 400;         // ensemble steps discarded per chain
  int steps = 1200;          // ensemble steps kept per chain (before thinning)
  int thin = 4;              // keep every thin-th step
  double stretch = 2.0;      // a of the stretch move (Goodman & Weare 2010 recommend 2), > 1
  int start_candidates = 40; // uniform candidates per walker for the starting positions
  // Differential-evolution moves mixed with the stretch move (ter Braak 2006, Stat. Comput. 16,
  // "A Markov chain Monte Carlo version of the genetic algorithm Differential Evolution"; ter
  // Braak & Vrugt 2008, Stat. Comput. 18): a walker's move is DE with probability de_fraction,
  // Y = X_k + gamma (X_j - X_l), gamma = 2.38 / sqrt(2 d) x U(0.9, 1.1), and gamma = 1 with
  // probability de_jump (a jump between modes of the same shape). The stretch move alone
  // crawls along a long, bent ridge; DE proposes steps of the ridge's own length and direction.
  double de_fraction = 0.5;  // in [0, 1]
  double de_jump = 0.1;      // in [0, 1]
  bool find_mode = true;     // BOBYQA from the best sample
  std::uint64_t seed = 1;
};

// Throws std::invalid_argument naming the field and the rule broken.
void validate(const SamplerOptions& o, int dimension);

struct PosteriorSamples {
  Eigen::MatrixXd u;            // kept draws x d (coded), ordered chain, step, walker
  Eigen::VectorXd log_density;  // at each draw
  int chains = 0, walkers = 0, kept_steps = 0;
  double acceptance_rate = 0.0; // accepted / proposed over the kept steps
  int reset_walkers = 0;        // walkers moved out of pockets half-way through burn-in (all chains)
  Eigen::VectorXd r_hat;        // split R-hat per parameter (walkers as sequences)
  Eigen::VectorXd ess;          // effective sample size per parameter
  Eigen::VectorXd mode;         // coded; the best sample when find_mode is off
  double mode_log_density = 0.0;
  std::string message;          // how the mode search ended; why sampling stopped if it did
  bool ok = false;              // false when no candidate had a finite density
};

PosteriorSamples sample_posterior(const LogDensity& log_density, int dimension, const SamplerOptions& o);

// The diagnostics alone, for draws arranged as sequences (each column of a matrix one
// sequence's draws of one parameter): split R-hat and ESS (BDA3 section 11.4-11.5).
double split_r_hat(const Eigen::MatrixXd& draws);
double effective_sample_size(const Eigen::MatrixXd& draws);

}  // namespace bpmcal::calib
