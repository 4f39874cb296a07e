#include "calibration/calibrate/posterior_sampler.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "rng/rng.hpp"

namespace bpmcal::calib {

namespace {

constexpr double kLog2Pi = 1.8378770664093454836;
constexpr double kNegInf = -std::numeric_limits<double>::infinity();

bool in_box(const Eigen::VectorXd& u) { return (u.array().abs() <= 1.0).all(); }

struct Ensemble {
  Eigen::MatrixXd x;   // walkers x d
  Eigen::VectorXd lp;  // ln density of each walker
};

// The starting ensemble: the `walkers` best of start_candidates x walkers uniform points.
bool start_ensemble(const LogDensity& f, int d, const SamplerOptions& o, Rng& rng, Ensemble& e) {
  const int nc = o.start_candidates * o.walkers;
  Eigen::MatrixXd c(nc, d);
  std::vector<double> lp(static_cast<std::size_t>(nc));
  for (int i = 0; i < nc; ++i) {
    for (int j = 0; j < d; ++j) c(i, j) = rng.uniform(-1.0, 1.0);
    const double v = f(c.row(i).transpose());
    lp[static_cast<std::size_t>(i)] = std::isnan(v) ? kNegInf : v;
  }
  std::vector<int> order(static_cast<std::size_t>(nc));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return lp[static_cast<std::size_t>(a)] > lp[static_cast<std::size_t>(b)]; });
  if (!std::isfinite(lp[static_cast<std::size_t>(order[static_cast<std::size_t>(o.walkers - 1)])])) return false;
  e.x.resize(o.walkers, d);
  e.lp.resize(o.walkers);
  for (int w = 0; w < o.walkers; ++w) {
    e.x.row(w) = c.row(order[static_cast<std::size_t>(w)]);
    e.lp(w) = lp[static_cast<std::size_t>(order[static_cast<std::size_t>(w)])];
  }
  return true;
}

// One sweep over the ensemble: each walker in turn proposes a stretch move (Foreman-Mackey et
// al. 2013, eqs. 7, 9, 10) or, with probability de_fraction, a differential-evolution move (ter
// Braak 2006, eq. 2; symmetric, so accepted with min(1, p(Y)/p(X_k))), against the current
// positions of the others. Six draws per walker, whatever happens, so that streams stay aligned.
// Returns the number accepted.
int sweep(const LogDensity& f, const SamplerOptions& o, Rng& rng, Ensemble& e) {
  const int W = static_cast<int>(e.x.rows()), d = static_cast<int>(e.x.cols());
  const double a = o.stretch;
  const double gamma0 = 2.38 / std::sqrt(2.0 * d);  // ter Braak 2006's optimal scale for a Gaussian
  int accepted = 0;
  for (int k = 0; k < W; ++k) {
    const bool de = rng.uniform01() < o.de_fraction;
    // Two distinct partners j, l among the W - 1 others (l only used by DE).
    int j = std::min(W - 2, static_cast<int>(rng.uniform01() * (W - 1)));
    if (j >= k) ++j;
    int l = std::min(W - 3, static_cast<int>(rng.uniform01() * (W - 2)));
    if (l >= std::min(j, k)) ++l;
    if (l >= std::max(j, k)) ++l;
    const double r1 = rng.uniform01(), r2 = rng.uniform01();
    const double u_accept = rng.uniform01();
    Eigen::VectorXd y;
    double log_jacobian = 0.0;
    if (de) {
      const double gamma = r2 < o.de_jump ? 1.0 : gamma0 * (0.9 + 0.2 * r1);
      y = e.x.row(k).transpose() + gamma * (e.x.row(j) - e.x.row(l)).transpose();
    } else {
      const double s = (a - 1.0) * r1 + 1.0;
      const double z = s * s / a;  // density ~ 1/sqrt(z) on [1/a, a] (eq. 10), by inversion
      y = e.x.row(j).transpose() + z * (e.x.row(k) - e.x.row(j)).transpose();
      log_jacobian = (d - 1) * std::log(z);  // eq. 9
    }
    const double lpy = in_box(y) ? f(y) : kNegInf;
    if (!std::isfinite(lpy) || std::isnan(lpy)) continue;
    if (std::log(u_accept) < log_jacobian + lpy - e.lp(k)) {
      e.x.row(k) = y.transpose();
      e.lp(k) = lpy;
      ++accepted;
    }
  }
  return accepted;
}

// Walkers left in a pocket far below the ensemble's best are moved onto a walker drawn from
// the rest. The stretch move cannot leave a local maximum whose density exceeds that of every
// point between it and the others, and one such walker holds the ensemble's R-hat far from 1
// (an emulator's wiggle away from its evaluations makes such pockets). "Far below": for a
// d-dimensional Gaussian 2 (ln p_max - ln p) ~ chi^2_d, and the cut is its mean plus 10 of its
// standard deviations. Applied once, half-way through burn-in, so the kept draws are those of
// the unchanged Markov chain. Returns the number of walkers moved.
int reset_stranded(Ensemble& e, Rng& rng) {
  const int W = static_cast<int>(e.x.rows());
  const double d = static_cast<double>(e.x.cols());
  const double cut = e.lp.maxCoeff() - 0.5 * (d + 10.0 * std::sqrt(2.0 * d));
  std::vector<int> good;
  for (int w = 0; w < W; ++w)
    if (e.lp(w) >= cut) good.push_back(w);
  int moved = 0;
  for (int w = 0; w < W; ++w) {
    if (e.lp(w) >= cut) continue;
    const int g = good[std::min(good.size() - 1, static_cast<std::size_t>(rng.uniform01() * static_cast<double>(good.size())))];
    e.x.row(w) = e.x.row(g);
    e.lp(w) = e.lp(g);
    ++moved;
  }
  return moved;
}

// BOBYQA from the best sample, within the box.
void find_mode(const LogDensity& f, PosteriorSamples& out) {
  Eigen::Index best;
  out.log_density.maxCoeff(&best);
  std::vector<double> x(static_cast<std::size_t>(out.u.cols()));
  for (Eigen::Index j = 0; j < out.u.cols(); ++j) x[static_cast<std::size_t>(j)] = out.u(best, j);
  out.mode = out.u.row(best).transpose();
  out.mode_log_density = out.log_density(best);
  const unsigned d = static_cast<unsigned>(x.size());
  struct Data {
    const LogDensity* f;
  } data{&f};
  nlopt::opt opt(nlopt::LN_BOBYQA, d);
  opt.set_lower_bounds(std::vector<double>(d, -1.0));
  opt.set_upper_bounds(std::vector<double>(d, 1.0));
  opt.set_min_objective(
      [](unsigned n, const double* x, double*, void* p) {
        const double v = (*static_cast<Data*>(p)->f)(Eigen::Map<const Eigen::VectorXd>(x, n));
        // Outside the support: far worse than any sample, finite for BOBYQA's models.
        return std::isfinite(v) ? -v : 1e300;
      },
      &data);
  opt.set_maxeval(2000);
  opt.set_xtol_abs(1e-8);
  opt.set_initial_step(0.05);
  double fx = -out.mode_log_density;
  try {
    opt.optimize(x, fx);
    out.message += "mode: BOBYQA converged";
  } catch (const nlopt::roundoff_limited&) {
    // NLopt documents the point reached as still useful; it is compared with the best sample below.
    out.message += "mode: BOBYQA roundoff-limited (the point reached is kept if better)";
  } catch (const std::runtime_error& e) {
    out.message += std::string("mode: BOBYQA failed (") + e.what() + "); the best sample is the mode";
    return;
  }
  if (-fx > out.mode_log_density) {
    out.mode = Eigen::Map<const Eigen::VectorXd>(x.data(), d);
    out.mode_log_density = -fx;
  }
}

}  // namespace

double calibration_log_likelihood(const std::vector<TargetModel>& targets, const Eigen::VectorXd& u) {
  if (!in_box(u)) return kNegInf;
  double ll = 0.0;
  for (const TargetModel& t : targets) {
    const GpPrediction p = t.emulator->predict(u);
    const double v = t.measured_se * t.measured_se + (t.emulator_variance ? p.latent_variance : 0.0) +
                     (t.batch_variance ? t.batch_variance(u) : 0.0);
    const double r = t.measured - p.mean;
    ll += -0.5 * r * r / v - 0.5 * (kLog2Pi + std::log(v));
  }
  return ll;
}

LogDensity calibration_log_posterior(std::vector<TargetModel> targets, LogDensity log_prior) {
  return [targets = std::move(targets), log_prior = std::move(log_prior)](const Eigen::VectorXd& u) {
    const double lp = log_prior ? log_prior(u) : 0.0;
    if (!std::isfinite(lp)) return kNegInf;
    return lp + calibration_log_likelihood(targets, u);
  };
}

void validate(const SamplerOptions& o, int d) {
  auto fail = [](const std::string& s) { throw std::invalid_argument("posterior sampler: " + s); };
  if (d < 1) fail("dimension = " + std::to_string(d) + " must be >= 1");
  if (o.walkers < 2 * d + 2 || o.walkers % 2 != 0)
    fail("SamplerOptions.walkers = " + std::to_string(o.walkers) + " must be even and >= 2 d + 2 = " + std::to_string(2 * d + 2));
  if (o.chains < 1) fail("SamplerOptions.chains = " + std::to_string(o.chains) + " must be >= 1");
  if (o.burn_in < 0) fail("SamplerOptions.burn_in must be >= 0");
  if (o.thin < 1) fail("SamplerOptions.thin must be >= 1");
  if (o.steps < 4 * o.thin) fail("SamplerOptions.steps must be >= 4 thin (two halves of two kept steps for R-hat)");
  if (!(o.stretch > 1.0)) fail("SamplerOptions.stretch must be > 1");
  if (o.start_candidates < 1) fail("SamplerOptions.start_candidates must be >= 1");
  if (!(o.de_fraction >= 0.0 && o.de_fraction <= 1.0)) fail("SamplerOptions.de_fraction must be in [0, 1]");
  if (!(o.de_jump >= 0.0 && o.de_jump <= 1.0)) fail("SamplerOptions.de_jump must be in [0, 1]");
}

double split_r_hat(const Eigen::MatrixXd& draws) {
  // BDA3 section 11.4: each sequence cut in two halves; R-hat = sqrt(var+ / W), var+ = (n-1)/n W + B/n.
  const Eigen::Index n = draws.rows() / 2, m = 2 * draws.cols();
  Eigen::VectorXd mean(m), var(m);
  for (Eigen::Index c = 0; c < draws.cols(); ++c)
    for (int h = 0; h < 2; ++h) {
      const Eigen::VectorXd s = draws.col(c).segment(h * n, n);
      mean(2 * c + h) = s.mean();
      var(2 * c + h) = (s.array() - s.mean()).square().sum() / static_cast<double>(n - 1);
    }
  const double W = var.mean();
  const double B_over_n = (mean.array() - mean.mean()).square().sum() / static_cast<double>(m - 1);
  const double var_plus = (static_cast<double>(n - 1) / static_cast<double>(n)) * W + B_over_n;
  return W > 0.0 ? std::sqrt(var_plus / W) : std::numeric_limits<double>::quiet_NaN();
}

double effective_sample_size(const Eigen::MatrixXd& draws) {
  // BDA3 eqs. 11.7-11.8: rho_t = 1 - V_t / (2 var+), V_t the variogram at lag t, summed in
  // pairs (Geyer's initial positive sequence) until a pair is negative.
  const Eigen::Index n = draws.rows(), m = draws.cols();
  Eigen::VectorXd mean(m);
  double W = 0.0;
  for (Eigen::Index c = 0; c < m; ++c) {
    mean(c) = draws.col(c).mean();
    W += (draws.col(c).array() - mean(c)).square().sum() / static_cast<double>(n - 1);
  }
  W /= static_cast<double>(m);
  const double B_over_n = m > 1 ? (mean.array() - mean.mean()).square().sum() / static_cast<double>(m - 1) : 0.0;
  const double var_plus = (static_cast<double>(n - 1) / static_cast<double>(n)) * W + B_over_n;
  if (!(var_plus > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  auto rho = [&](Eigen::Index t) {
    const double v = (draws.bottomRows(n - t) - draws.topRows(n - t)).array().square().sum() / static_cast<double>(m * (n - t));
    return 1.0 - v / (2.0 * var_plus);
  };
  double sum = 0.0;  // sum_{t >= 1} rho_t over the positive pairs
  for (Eigen::Index t = 1; t + 1 < n; t += 2) {
    const double pair = rho(t) + rho(t + 1);
    if (pair < 0.0) break;
    sum += pair;
  }
  return static_cast<double>(m * n) / (1.0 + 2.0 * sum);
}

PosteriorSamples sample_posterior(const LogDensity& f, int d, const SamplerOptions& o) {
  validate(o, d);
  PosteriorSamples out;
  out.chains = o.chains;
  out.walkers = o.walkers;
  out.kept_steps = o.steps / o.thin;
  const Eigen::Index per_chain = static_cast<Eigen::Index>(out.kept_steps) * o.walkers;
  out.u.resize(per_chain * o.chains, d);
  out.log_density.resize(per_chain * o.chains);
  long accepted = 0, proposed = 0;
  for (int c = 0; c < o.chains; ++c) {
    Rng rng(o.seed + static_cast<std::uint64_t>(c));
    Ensemble e;
    if (!start_ensemble(f, d, o, rng, e)) {
      out.message = "fewer than `walkers` of the starting candidates have a finite density; widen the prior or check the targets";
      return out;
    }
    for (int s = 0; s < o.burn_in / 2; ++s) sweep(f, o, rng, e);
    out.reset_walkers += reset_stranded(e, rng);
    for (int s = o.burn_in / 2; s < o.burn_in; ++s) sweep(f, o, rng, e);
    Eigen::Index row = c * per_chain;
    for (int s = 0; s < o.steps; ++s) {
      accepted += sweep(f, o, rng, e);
      proposed += o.walkers;
      if ((s + 1) % o.thin != 0) continue;
      out.u.middleRows(row, o.walkers) = e.x;
      out.log_density.segment(row, o.walkers) = e.lp;
      row += o.walkers;
    }
  }
  out.acceptance_rate = static_cast<double>(accepted) / static_cast<double>(proposed);
  // Each walker's kept draws are one sequence: rows of the matrix are kept steps.
  out.r_hat.resize(d);
  out.ess.resize(d);
  const int seqs = o.chains * o.walkers;
  for (int j = 0; j < d; ++j) {
    Eigen::MatrixXd draws(out.kept_steps, seqs);
    for (int c = 0; c < o.chains; ++c)
      for (int s = 0; s < out.kept_steps; ++s)
        for (int w = 0; w < o.walkers; ++w) draws(s, c * o.walkers + w) = out.u(c * per_chain + s * o.walkers + w, j);
    out.r_hat(j) = split_r_hat(draws);
    out.ess(j) = effective_sample_size(draws);
  }
  out.ok = true;
  if (out.reset_walkers > 0)
    out.message = std::to_string(out.reset_walkers) + " walkers stranded far below the ensemble were moved onto others during burn-in; ";
  if (o.find_mode) {
    find_mode(f, out);
  } else {
    Eigen::Index best;
    out.mode_log_density = out.log_density.maxCoeff(&best);
    out.mode = out.u.row(best).transpose();
  }
  return out;
}

}  // namespace bpmcal::calib
