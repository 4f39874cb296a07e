#include "calibration/calibrate/gp_emulator.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace bpmcal::calib {

namespace {

constexpr double kLog2Pi = 1.8378770664093454836;
constexpr double kSqrt5 = 2.2360679774997896964;
// What the likelihood maximisation sees where K cannot be factorised: far worse than any
// factorisable point (a -ln p of this size would be a likelihood of e^-1e6), finite so that
// BOBYQA's quadratic models stay defined.
constexpr double kUnfactorisablePenalty = 1e6;
// Fixed starts of the maximisation: every length scale equal to one of these (coded units).
constexpr double kStartLengths[] = {0.5, 1.0, 2.0, 0.25, 4.0, 8.0};

// Lower Cholesky factor of M + j I, j growing tenfold from `first` while the factorisation
// fails; false once j would pass `last`.
bool cholesky_with_jitter(const Eigen::MatrixXd& M, double first, double last, Eigen::MatrixXd& L, double& used) {
  const Eigen::Index n = M.rows();
  for (double j = first; j <= last; j *= 10.0) {
    Eigen::MatrixXd Mj = M;
    Mj.diagonal().array() += j;
    Eigen::LLT<Eigen::MatrixXd> llt(Mj);
    if (llt.info() == Eigen::Success) {
      L = llt.matrixL();
      used = j;
      return true;
    }
  }
  L.resize(n, n);
  return false;
}

Eigen::MatrixXd solve_with_factor(const Eigen::MatrixXd& L, const Eigen::MatrixXd& B) {
  const Eigen::MatrixXd z = L.triangularView<Eigen::Lower>().solve(B);
  return L.transpose().triangularView<Eigen::Upper>().solve(z);
}

}  // namespace

const char* kernel_name(GpKernel k) {
  return k == GpKernel::squared_exponential ? "squared_exponential" : "matern52";
}

void validate(const GpData& data, const GpOptions& o) {
  auto fail = [](const std::string& s) { throw std::invalid_argument("gp emulator: " + s); };
  const Eigen::Index n = data.u.rows();
  if (n < 1) fail("GpData.u has no rows");
  if (data.u.cols() < 1) fail("GpData.u has no columns (parameters)");
  if (data.y.size() != n) fail("GpData.y has " + std::to_string(data.y.size()) + " values for " + std::to_string(n) + " points");
  if (data.noise_variance.size() != n)
    fail("GpData.noise_variance has " + std::to_string(data.noise_variance.size()) + " values for " + std::to_string(n) + " points");
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(data.y(i))) fail("GpData.y(" + std::to_string(i) + ") is not finite");
    if (!(data.noise_variance(i) >= 0.0) || !std::isfinite(data.noise_variance(i)))
      fail("GpData.noise_variance(" + std::to_string(i) + ") = " + std::to_string(data.noise_variance(i)) + " must be finite and >= 0");
    if (!data.u.row(i).allFinite()) fail("GpData.u row " + std::to_string(i) + " is not finite");
  }
  if (o.starts < 1 || o.starts > 6) fail("GpOptions.starts = " + std::to_string(o.starts) + " must be in 1..6");
  if (o.max_evaluations < 10) fail("GpOptions.max_evaluations = " + std::to_string(o.max_evaluations) + " must be >= 10");
  if (!(o.min_length > 0.0) || !(o.max_length > o.min_length))
    fail("GpOptions.min_length, max_length must satisfy 0 < min_length < max_length");
  if (!(o.jitter > 0.0) || !(o.max_jitter >= o.jitter)) fail("GpOptions.jitter must be > 0 and <= max_jitter");
}

double GpEmulator::scaled_r2(const double* a, const double* b) const {
  double r2 = 0.0;
  for (Eigen::Index j = 0; j < inv_length2_.size(); ++j) r2 += (a[j] - b[j]) * (a[j] - b[j]) * inv_length2_(j);
  return r2;
}

double GpEmulator::kernel_of_r2(double r2) const {
  if (options_.kernel == GpKernel::squared_exponential) return signal_variance_ * std::exp(-0.5 * r2);  // R&W eq. 4.9 (ARD, eq. 5.1)
  const double r = std::sqrt(r2);
  return signal_variance_ * (1.0 + kSqrt5 * r + 5.0 / 3.0 * r2) * std::exp(-kSqrt5 * r);  // R&W eq. 4.17, nu = 5/2
}

Eigen::VectorXd GpEmulator::basis(const Eigen::VectorXd& u) const {
  if (options_.mean == GpMean::constant) return Eigen::VectorXd::Ones(1);
  Eigen::VectorXd h(u.size() + 1);
  h(0) = 1.0;
  h.tail(u.size()) = u;
  return h;
}

GpEmulator make_gp_emulator(const GpData& data, const GpOptions& options, const GpHyperparameters& hyper) {
  validate(data, options);
  GpEmulator g;
  g.data_ = data;
  g.options_ = options;
  g.hyper_ = hyper;
  const Eigen::Index n = data.u.rows(), d = data.u.cols();
  if (hyper.log_length.size() != d)
    throw std::invalid_argument("gp emulator: GpHyperparameters.log_length has " + std::to_string(hyper.log_length.size()) +
                                " values for " + std::to_string(d) + " parameters");
  g.inv_length2_ = (-2.0 * hyper.log_length.array()).exp();
  g.signal_variance_ = std::exp(hyper.log_signal_variance);
  g.ut_ = data.u.transpose();
  const Eigen::Index m = options.mean == GpMean::constant ? 1 : d + 1;
  if (n <= m) {
    g.message_ = "only " + std::to_string(n) + " points for " + std::to_string(m) + " mean coefficients; need more points";
    return g;
  }
  g.H_.resize(n, m);
  for (Eigen::Index i = 0; i < n; ++i) g.H_.row(i) = g.basis(data.u.row(i).transpose()).transpose();

  const double sf2 = std::exp(hyper.log_signal_variance);
  Eigen::MatrixXd K(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j <= i; ++j) K(i, j) = K(j, i) = g.kernel_of_r2(g.scaled_r2(g.ut_.col(i).data(), g.ut_.col(j).data()));
  // Heteroscedastic nugget: the independent part of each evaluation's own noise plus the common one.
  K.diagonal() += std::exp(hyper.log_noise_scale) * data.noise_variance + Eigen::VectorXd::Constant(n, hyper.common_noise_variance);
  if (!cholesky_with_jitter(K, options.jitter * sf2, options.max_jitter * sf2, g.L_, g.jitter_)) {
    g.message_ = "the covariance is not positive definite with a jitter of " + std::to_string(options.max_jitter) +
                 " x signal variance (duplicate noise-free points, or length scales far longer than the spacing)";
    return g;
  }
  g.KinvH_ = solve_with_factor(g.L_, g.H_);
  Eigen::MatrixXd A = g.H_.transpose() * g.KinvH_;
  A = 0.5 * (A + A.transpose());
  Eigen::LLT<Eigen::MatrixXd> llA(A);
  if (llA.info() != Eigen::Success) {
    g.message_ = "the mean's basis is singular at these points (H' K^-1 H not positive definite): use a constant mean";
    return g;
  }
  g.LA_ = llA.matrixL();
  // Generalised least squares, R&W eq. 2.42's beta-bar with a vague prior.
  g.beta_ = llA.solve(g.KinvH_.transpose() * data.y);
  const Eigen::VectorXd r = data.y - g.H_ * g.beta_;
  g.alpha_ = solve_with_factor(g.L_, r);
  // R&W eq. 2.45: -1/2 r' K^-1 r - 1/2 ln|K| - 1/2 ln|A| - (n - m)/2 ln 2 pi.
  g.log_ml_ = -0.5 * r.dot(g.alpha_) - g.L_.diagonal().array().log().sum() - g.LA_.diagonal().array().log().sum() -
              0.5 * static_cast<double>(n - m) * kLog2Pi;
  g.ok_ = true;
  return g;
}

GpPrediction GpEmulator::predict(const Eigen::VectorXd& u, double noise_variance) const {
  GpPrediction p;
  if (!ok_) {
    p.mean = p.latent_variance = p.observation_variance = std::numeric_limits<double>::quiet_NaN();
    return p;
  }
  const Eigen::Index n = data_.u.rows();
  Eigen::VectorXd ks(n);
  for (Eigen::Index i = 0; i < n; ++i) ks(i) = kernel_of_r2(scaled_r2(u.data(), ut_.col(i).data()));
  const Eigen::VectorXd h = basis(u);
  p.mean = h.dot(beta_) + ks.dot(alpha_);  // R&W eq. 2.41
  const Eigen::VectorXd v = L_.triangularView<Eigen::Lower>().solve(ks);
  double var = signal_variance_ - v.squaredNorm();  // R&W eq. 2.26
  // The uncertainty of beta: R' A^-1 R with R = h - H' K^-1 k* (R&W eq. 2.42).
  const Eigen::VectorXd R = h - KinvH_.transpose() * ks;
  var += LA_.triangularView<Eigen::Lower>().solve(R).squaredNorm();
  p.latent_variance = std::max(var, 0.0);
  p.observation_variance = p.latent_variance + std::exp(hyper_.log_noise_scale) * noise_variance + hyper_.common_noise_variance;
  return p;
}

Eigen::VectorXd GpEmulator::mean_gradient(const Eigen::VectorXd& u) const {
  const Eigen::Index n = data_.u.rows(), d = data_.u.cols();
  Eigen::VectorXd g = Eigen::VectorXd::Zero(d);
  if (!ok_) return Eigen::VectorXd::Constant(d, std::numeric_limits<double>::quiet_NaN());
  if (options_.mean == GpMean::linear) g = beta_.tail(d);
  const double sf2 = signal_variance_;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::VectorXd delta = u - ut_.col(i);
    const double r2 = (delta.array().square() * inv_length2_.array()).sum();
    // dk/du_j = -c(r) delta_j / l_j^2: c = k for the SE kernel; for Matern 5/2,
    // c = sf2 (5/3)(1 + sqrt5 r) exp(-sqrt5 r) (the derivative of R&W eq. 4.17 in r, over r).
    double c;
    if (options_.kernel == GpKernel::squared_exponential) {
      c = sf2 * std::exp(-0.5 * r2);
    } else {
      const double r = std::sqrt(r2);
      c = sf2 * 5.0 / 3.0 * (1.0 + kSqrt5 * r) * std::exp(-kSqrt5 * r);
    }
    g.array() -= alpha_(i) * c * delta.array() * inv_length2_.array();
  }
  return g;
}

double predicted_r2_over(const Eigen::VectorXd& y, const GpLeaveOneOut& loo, const std::vector<bool>& keep) {
  double sum = 0.0, press = 0.0;
  int n = 0;
  for (Eigen::Index i = 0; i < y.size(); ++i)
    if (keep[static_cast<std::size_t>(i)]) {
      sum += y(i);
      press += loo.residual(i) * loo.residual(i);
      ++n;
    }
  double ss = 0.0;
  for (Eigen::Index i = 0; i < y.size(); ++i)
    if (keep[static_cast<std::size_t>(i)]) ss += (y(i) - sum / n) * (y(i) - sum / n);
  return n >= 3 && ss > 0.0 ? 1.0 - press / ss : std::numeric_limits<double>::quiet_NaN();
}

GpLeaveOneOut GpEmulator::leave_one_out() const {
  GpLeaveOneOut out;
  const Eigen::Index n = data_.u.rows();
  if (!ok_) {
    out.residual = out.variance = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::quiet_NaN());
    out.press = out.predicted_r2 = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  // Dubrule 1983: Q = K^-1 - K^-1 H A^-1 H' K^-1; Q y = alpha; e_i = (Q y)_i / Q_ii,
  // var_i = 1 / Q_ii (R&W eq. 5.12 when there is no mean to re-estimate).
  const Eigen::MatrixXd Kinv = solve_with_factor(L_, Eigen::MatrixXd::Identity(n, n));
  const Eigen::MatrixXd W = LA_.triangularView<Eigen::Lower>().solve(KinvH_.transpose());  // m x n
  out.residual.resize(n);
  out.variance.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double q = Kinv(i, i) - W.col(i).squaredNorm();
    out.residual(i) = alpha_(i) / q;
    // The jitter sat on K's diagonal as part of point i's noise; a new evaluation's
    // observation variance (predict) does not carry it.
    out.variance(i) = 1.0 / q - jitter_;
  }
  out.press = out.residual.squaredNorm();
  const double ss = (data_.y.array() - data_.y.mean()).square().sum();
  out.predicted_r2 = ss > 0.0 ? 1.0 - out.press / ss : std::numeric_limits<double>::quiet_NaN();
  return out;
}

GpEmulator GpEmulator::conditioned_on(const Eigen::VectorXd& u, double noise_variance) const {
  GpData d = data_;
  const Eigen::Index n = d.u.rows();
  d.u.conservativeResize(n + 1, Eigen::NoChange);
  d.u.row(n) = u.transpose();
  d.y.conservativeResize(n + 1);
  d.y(n) = predict(u).mean;
  d.noise_variance.conservativeResize(n + 1);
  d.noise_variance(n) = noise_variance;
  return make_gp_emulator(d, options_, hyper_);
}

GpEmulator fit_gp_emulator(const GpData& data, const GpOptions& options) {
  validate(data, options);
  const Eigen::Index n = data.u.rows(), d = data.u.cols();
  const bool common = options.fit_common_noise, scaled = options.fit_noise_scale;
  const Eigen::Index m = options.mean == GpMean::constant ? 1 : d + 1;
  if (n <= m) {  // nothing to maximise: make_gp_emulator says why
    GpHyperparameters h;
    h.log_length = Eigen::VectorXd::Zero(d);
    return make_gp_emulator(data, options, h);
  }
  // x = (ln lengths, ln signal variance, [ln s_c^2], [ln lambda]).
  const Eigen::Index ic = d + 1, is = d + 1 + (common ? 1 : 0);
  const unsigned dim = static_cast<unsigned>(is + (scaled ? 1 : 0));
  // The scale of the signal: the sample variance of y, or the noise where y barely varies.
  const double var_y = n > 1 ? (data.y.array() - data.y.mean()).square().sum() / static_cast<double>(n - 1) : 0.0;
  const double s2 = std::max({var_y, data.noise_variance.mean(), 1e-12 * (1.0 + data.y.squaredNorm() / static_cast<double>(n))});

  std::vector<double> lo(dim), hi(dim);
  for (Eigen::Index j = 0; j < d; ++j) lo[j] = std::log(options.min_length), hi[j] = std::log(options.max_length);
  lo[d] = std::log(s2) - std::log(1e6), hi[d] = std::log(s2) + std::log(1e3);
  if (common) lo[ic] = std::log(s2) - std::log(1e8), hi[ic] = std::log(s2);
  if (scaled) lo[is] = std::log(1e-3), hi[is] = 0.0;

  auto hyper_of = [&](const double* x) {
    GpHyperparameters h;
    h.log_length = Eigen::Map<const Eigen::VectorXd>(x, d);
    h.log_signal_variance = x[d];
    h.common_noise_variance = common ? std::exp(x[ic]) : 0.0;
    h.log_noise_scale = scaled ? x[is] : 0.0;
    return h;
  };
  std::function<double(const double*)> objective = [&](const double* x) {
    const GpEmulator g = make_gp_emulator(data, options, hyper_of(x));
    return g.ok() ? -g.log_marginal_likelihood() : kUnfactorisablePenalty;
  };

  std::vector<double> best_x;
  double best_f = std::numeric_limits<double>::infinity();
  int converged = 0;
  std::ostringstream notes;
  for (int s = 0; s < options.starts; ++s) {
    std::vector<double> x(dim);
    for (Eigen::Index j = 0; j < d; ++j) x[j] = std::clamp(std::log(kStartLengths[s]), lo[j], hi[j]);
    x[d] = std::log(s2);
    if (common) x[ic] = std::log(s2) - std::log(100.0);
    if (scaled) x[is] = std::log(0.5);
    nlopt::opt opt(nlopt::LN_BOBYQA, dim);
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective(
        [](unsigned, const double* x, double*, void* f) { return (*static_cast<std::function<double(const double*)>*>(f))(x); },
        &objective);
    opt.set_maxeval(options.max_evaluations);
    opt.set_xtol_abs(1e-6);
    opt.set_ftol_abs(1e-9);
    opt.set_initial_step(0.5);
    double f = objective(x.data());
    try {
      if (opt.optimize(x, f) == nlopt::MAXEVAL_REACHED)
        notes << " start " << s << " stopped at max_evaluations;";
      else
        ++converged;
    } catch (const nlopt::roundoff_limited&) {
      // NLopt documents the point as still useful: x holds the best found; it competes as is.
      notes << " start " << s << " roundoff-limited;";
    } catch (const std::runtime_error& e) {
      // A generic NLopt failure: this start is dropped.
      notes << " start " << s << " failed (" << e.what() << ");";
      continue;
    }
    if (f < best_f) best_f = f, best_x = x;
  }
  if (best_x.empty()) {
    GpEmulator g;
    g.data_ = data;
    g.options_ = options;
    g.message_ = "every start of the likelihood maximisation failed:" + notes.str();
    return g;
  }
  GpEmulator g = make_gp_emulator(data, options, hyper_of(best_x.data()));
  std::ostringstream msg;
  msg << converged << " of " << options.starts << " starts converged; ln p = " << g.log_marginal_likelihood()
      << "; jitter " << g.jitter_used() << notes.str();
  if (g.ok()) g.message_ = msg.str();
  return g;
}

}  // namespace bpmcal::calib
