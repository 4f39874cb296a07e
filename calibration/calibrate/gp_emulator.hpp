#pragma once
// Gaussian-process emulator of one target statistic over the coded parameters, with the noise
// of each evaluation modelled instead of fitted.
//
// Why. Each evaluation of the calibration is a batch of ~32 virtual rocks; its target
// statistics (log mean strength, Weibull modulus, log median compression, ...) are estimates
// whose standard errors the batch itself gives (bootstrap over its rocks). A polynomial fitted
// by least squares to 14 such points treats that scatter as signal or as one common error; a
// search on the raw evaluations picks the luckiest draw. Here every evaluation i enters with
// its own noise variance s_i^2, the emulator says how well it knows the target at any point,
// and the posterior (posterior_sampler.hpp) carries both into the parameters' intervals.
//
// Model (Rasmussen & Williams 2006, "Gaussian Processes for Machine Learning", hereafter R&W):
//   y_i = h(u_i)' beta + f(u_i) + e_i,   f ~ GP(0, k),   e_i ~ N(0, lambda s_i^2 + s_c^2)
// with u in [-1, 1]^d (doe/factor.hpp coding), h(u) = (1) or (1, u_1, ..., u_d) (constant or
// linear mean), k an ARD squared-exponential or Matern-5/2 kernel (R&W eqs. 5.1 and 4.17 with
// one length scale per coded parameter), s_i^2 the per-point noise variance given by the
// caller (heteroscedastic nugget), lambda an optional fitted scale of it, and s_c^2 an optional
// extra noise common to all points (for scatter the bootstrap does not see).
// Why lambda. Common random numbers give every evaluation the same rocks, so most of a batch's
// sampling error (its bootstrap variance s_i^2) is shared between evaluations, an offset of the
// whole surface, and only a part lambda of it is independent from point to point. The nugget is
// that independent part; the shared offset is the posterior's to carry once (posterior_stage.hpp,
// "The anchor"). Taking lambda = 1 counts the shared part again at every point and makes the
// emulator's own variance too large between the points. lambda is in [1e-3, 1] and maximises
// the marginal likelihood with the other hyperparameters.
// The mean's coefficients beta have a vague prior (R&W section 2.7): beta is the generalised
// least-squares estimate, and the prediction variance, the marginal likelihood and the
// leave-one-out residuals all account for its being estimated. Those three are one model:
//   - prediction: R&W eqs. 2.25-2.26 plus the beta term of eq. 2.42;
//   - marginal likelihood of the hyperparameters: R&W eq. 2.45 (beta integrated out);
//   - leave-one-out: with Q = K^-1 - K^-1 H (H' K^-1 H)^-1 H' K^-1, the residual of point i
//     predicted from the others (beta re-estimated without it) is (Q y)_i / Q_ii and its
//     predictive variance 1 / Q_ii (Dubrule 1983, Math. Geol. 15, "Cross validation of kriging
//     in a unique neighborhood"; with a zero mean this is R&W eq. 5.12).
// The predicted R^2 = 1 - PRESS / SS (PRESS the sum of squared leave-one-out residuals, SS
// the sum of squares about the mean) is the figure the old polynomial surrogates reported,
// now for the emulator.
//
// Hyperparameters (ln length scales, ln signal variance, optionally ln s_c^2) maximise the
// marginal likelihood by NLopt's BOBYQA within bounds, from a fixed list of starts; the best
// start wins. The covariance is factorised by Eigen's LLT, with a jitter that starts at
// `jitter` x signal variance and grows tenfold while the factorisation fails. Nothing is
// threaded and the starts run in a fixed order, so the same input gives bit-identical output.
#include <Eigen/Dense>
#include <string>

namespace bpmcal::calib {

enum class GpKernel { squared_exponential, matern52 };
enum class GpMean { constant, linear };

const char* kernel_name(GpKernel k);

struct GpData {
  Eigen::MatrixXd u;               // n x d evaluation points (coded units, [-1, 1])
  Eigen::VectorXd y;               // n target values (units of the target)
  Eigen::VectorXd noise_variance;  // n per-point noise variances (units of the target squared), >= 0
};

struct GpOptions {
  GpKernel kernel = GpKernel::matern52;
  GpMean mean = GpMean::linear;
  bool fit_common_noise = false;   // add s_c^2, common to all points, as a hyperparameter
  bool fit_noise_scale = false;    // scale the given noise variances by a fitted lambda in [1e-3, 1]
  int starts = 4;                  // deterministic starts of the likelihood maximisation (1..6)
  int max_evaluations = 300;       // likelihood evaluations per start
  double min_length = 0.1;         // bounds on each length scale (coded units; the box is 2 wide)
  double max_length = 100.0;
  double jitter = 1e-12;           // first diagonal jitter (fraction of the signal variance)
  double max_jitter = 1e-4;        // the factorisation fails past this (fraction of the signal variance)
};

// Throws std::invalid_argument naming the field and the rule broken.
void validate(const GpData& data, const GpOptions& options);

struct GpHyperparameters {
  Eigen::VectorXd log_length;           // ln of the d length scales (coded units)
  double log_signal_variance = 0.0;     // ln sigma_f^2 (units of the target squared)
  double common_noise_variance = 0.0;   // s_c^2 (units of the target squared); 0 unless fitted
  double log_noise_scale = 0.0;         // ln lambda, the given noise variances' scale (-); 0 unless fitted
};

struct GpPrediction {
  double mean = 0.0;                  // predicted target (units of the target)
  double latent_variance = 0.0;       // of the noise-free target h' beta + f (units squared)
  double observation_variance = 0.0;  // of a new evaluation there: latent + lambda x its noise + s_c^2
};

struct GpLeaveOneOut {
  Eigen::VectorXd residual;  // y_i - prediction of y_i from the other points (units of the target)
  Eigen::VectorXd variance;  // predictive variance of y_i from the others, noise included (units squared)
  double press = 0.0;        // sum of squared residuals
  double predicted_r2 = 0.0; // 1 - PRESS / sum (y_i - mean y)^2
};

// 1 - PRESS / SS over the points i with keep[i] only (their leave-one-out residuals, the sum of
// squares about their own mean); NaN for fewer than 3 such points or no spread among them.
double predicted_r2_over(const Eigen::VectorXd& y, const GpLeaveOneOut& loo, const std::vector<bool>& keep);

class GpEmulator {
public:
  GpEmulator() = default;

  bool ok() const { return ok_; }
  // Why the factorisation failed, or how the fit ended (starts that converged, jitter used).
  const std::string& message() const { return message_; }

  // `noise_variance`: a new evaluation's own, unscaled (lambda applies, as to the data's).
  GpPrediction predict(const Eigen::VectorXd& u, double noise_variance = 0.0) const;
  // d(mean)/du at u (target units per coded unit), analytic.
  Eigen::VectorXd mean_gradient(const Eigen::VectorXd& u) const;
  GpLeaveOneOut leave_one_out() const;
  // The same hyperparameters with one more evaluation at u, of value its predicted mean: the
  // variance it leaves does not depend on the value (R&W eq. 2.26), so this is what a planned
  // evaluation will do to the emulator's uncertainty ("kriging believer").
  GpEmulator conditioned_on(const Eigen::VectorXd& u, double noise_variance) const;

  double log_marginal_likelihood() const { return log_ml_; }
  const GpHyperparameters& hyperparameters() const { return hyper_; }
  const Eigen::VectorXd& mean_coefficients() const { return beta_; }  // beta of h(u)' beta
  const GpData& data() const { return data_; }
  const GpOptions& options() const { return options_; }
  int dimension() const { return static_cast<int>(data_.u.cols()); }
  double jitter_used() const { return jitter_; }  // absolute diagonal jitter (units squared)

  friend GpEmulator make_gp_emulator(const GpData&, const GpOptions&, const GpHyperparameters&);
  friend GpEmulator fit_gp_emulator(const GpData&, const GpOptions&);

private:
  // k as a function of r^2 = sum_j (a_j - b_j)^2 / l_j^2, and that r^2 for two d-vectors.
  double kernel_of_r2(double r2) const;
  double scaled_r2(const double* a, const double* b) const;
  Eigen::VectorXd basis(const Eigen::VectorXd& u) const;

  GpData data_;
  GpOptions options_;
  GpHyperparameters hyper_;
  bool ok_ = false;
  std::string message_;
  Eigen::VectorXd inv_length2_;  // 1 / l_j^2
  double signal_variance_ = 0.0; // sigma_f^2
  Eigen::MatrixXd ut_;           // d x n: the points as columns, contiguous for the kernel
  Eigen::MatrixXd H_;            // n x m basis at the points
  Eigen::MatrixXd L_;            // lower Cholesky factor of K + diag(noise) + jitter
  Eigen::MatrixXd KinvH_;        // K^-1 H (n x m)
  Eigen::MatrixXd LA_;           // lower Cholesky factor of A = H' K^-1 H (m x m)
  Eigen::VectorXd beta_;         // generalised least-squares coefficients of the mean
  Eigen::VectorXd alpha_;        // K^-1 (y - H beta)
  double jitter_ = 0.0;
  double log_ml_ = 0.0;
};

// The emulator at given hyperparameters (no optimisation; lambda = exp(log_noise_scale) applies
// whatever options.fit_noise_scale says). ok() is false when K or A cannot be
// factorised within max_jitter, or when there are no more points than mean coefficients.
GpEmulator make_gp_emulator(const GpData& data, const GpOptions& options, const GpHyperparameters& hyper);
// Hyperparameters by maximum marginal likelihood (R&W eq. 2.45), BOBYQA from options.starts
// fixed starts (all length scales equal to 0.5, 1, 2, 0.25, 4, 8 coded units in turn; signal
// variance the sample variance of y; lambda 0.5).
GpEmulator fit_gp_emulator(const GpData& data, const GpOptions& options);

}  // namespace bpmcal::calib
