#include "calibration/calibrate/posterior_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "rng/rng.hpp"

namespace bpmcal::calib {

namespace {

// Linear interpolation between order statistics (Hyndman & Fan 1996, definition 7).
double quantile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double h = p * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(h);
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (h - static_cast<double>(i)) * (v[j] - v[i]);
}

std::vector<double> column(const Eigen::MatrixXd& m, Eigen::Index j) {
  return std::vector<double>(m.col(j).data(), m.col(j).data() + m.rows());
}

// ln theta for the log_parameters, one row per coded sample.
Eigen::MatrixXd log_natural(const Eigen::MatrixXd& coded, const std::vector<doe::Factor>& f, const std::vector<int>& idx) {
  Eigen::MatrixXd x(coded.rows(), static_cast<Eigen::Index>(idx.size()));
  for (Eigen::Index i = 0; i < coded.rows(); ++i)
    for (std::size_t a = 0; a < idx.size(); ++a)
      x(i, static_cast<Eigen::Index>(a)) =
          std::log(doe::to_natural(f[static_cast<std::size_t>(idx[a])], coded(i, idx[a])));
  return x;
}

double width95(const Eigen::VectorXd& z) {
  const std::vector<double> v(z.data(), z.data() + z.size());
  return quantile(v, 0.975) - quantile(v, 0.025);
}

std::string direction_text(const PrincipalDirection& p, const std::vector<doe::Factor>& f, const std::vector<int>& idx) {
  std::string s;
  char buf[96];
  for (std::size_t a = 0; a < idx.size(); ++a) {
    const double e = p.exponents_scaled(static_cast<Eigen::Index>(a));
    if (std::abs(e) < 0.05) continue;  // a twentieth of the leading power: not worth naming
    std::snprintf(buf, sizeof buf, "%s%s^%.2g", s.empty() ? "" : " x ", f[static_cast<std::size_t>(idx[a])].name.c_str(), e);
    s += buf;
  }
  std::snprintf(buf, sizeof buf, " to +-%.3g %%%s", 100.0 * p.relative_half_width95, p.not_identified ? " (not identified)" : "");
  return s + buf;
}

std::vector<PrincipalDirection> principal_directions(const Eigen::MatrixXd& coded, const std::vector<doe::Factor>& f,
                                                     const std::vector<int>& idx, const SummaryOptions& o) {
  std::vector<PrincipalDirection> out;
  if (idx.empty()) return out;
  const Eigen::MatrixXd x = log_natural(coded, f, idx);
  const Eigen::MatrixXd c = x.rowwise() - x.colwise().mean();
  const Eigen::MatrixXd C = c.transpose() * c / static_cast<double>(x.rows() - 1);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(C);  // eigenvalues ascending: best known first
  // The prior's samples, for each direction's prior width.
  Rng rng(o.seed);
  Eigen::MatrixXd prior(o.prior_samples, coded.cols());
  for (Eigen::Index i = 0; i < prior.size(); ++i) prior.data()[i] = rng.uniform(-1.0, 1.0);
  const Eigen::MatrixXd xp = log_natural(prior, f, idx);
  for (Eigen::Index k = 0; k < es.eigenvalues().size(); ++k) {
    PrincipalDirection p;
    p.exponents = es.eigenvectors().col(k);
    Eigen::Index lead;
    p.exponents.cwiseAbs().maxCoeff(&lead);
    if (p.exponents(lead) < 0.0) p.exponents = -p.exponents;
    p.exponents_scaled = p.exponents / p.exponents(lead);
    p.sd_log = std::sqrt(std::max(es.eigenvalues()(k), 0.0));
    const double w = width95(x * p.exponents);
    p.relative_half_width95 = std::expm1(0.5 * w);
    const double wp = width95(xp * p.exponents);
    p.prior_fraction = wp > 0.0 ? w / wp : 0.0;
    p.not_identified = p.prior_fraction >= o.unidentified_fraction;
    p.text = direction_text(p, f, idx);
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

ParameterCombination best_combination(const Eigen::MatrixXd& coded, const std::vector<doe::Factor>& f,
                                      const CombinationRequest& request) {
  ParameterCombination c;
  c.label = request.label;
  std::vector<std::size_t> idx;
  for (const std::string& name : request.names)
    for (std::size_t j = 0; j < f.size(); ++j)
      if (f[j].name == name) {
        idx.push_back(j);
        c.names.push_back(name);
        c.linear.push_back(!(f[j].low > 0.0));
      }
  if (idx.empty() || c.names.front() != request.names.front() || c.linear.front()) return c;
  Eigen::MatrixXd x(coded.rows(), static_cast<Eigen::Index>(idx.size()));
  for (Eigen::Index i = 0; i < coded.rows(); ++i)
    for (std::size_t a = 0; a < idx.size(); ++a) {
      const double v = doe::to_natural(f[idx[a]], coded(i, static_cast<Eigen::Index>(idx[a])));
      x(i, static_cast<Eigen::Index>(a)) = c.linear[a] ? v : std::log(v);
    }
  const Eigen::MatrixXd centred = x.rowwise() - x.colwise().mean();
  const Eigen::MatrixXd C = centred.transpose() * centred / static_cast<double>(x.rows() - 1);
  // The least variance of e' x under w' e = 1 is 1 / (w' C^-1 w) at e = C^-1 w / (w' C^-1 w)
  // (Lagrange). With w the lead alone it is the lead's conditional variance, 1 / P_00, at
  // e = P_0. / P_00: the regression of the lead on the others (Anderson 2003, sec. 2.5). The
  // group's least eigenvector scaled to w' e = 1 is another such product, no narrower, and much
  // wider where the unit members have a small share in it.
  Eigen::VectorXd w = Eigen::VectorXd::Zero(x.cols());
  w(0) = 1.0;
  if (!request.unit_members.empty()) {
    w.setZero();
    for (std::size_t a = 0; a < c.names.size(); ++a)
      if (!c.linear[a] && std::find(request.unit_members.begin(), request.unit_members.end(), c.names[a]) !=
                              request.unit_members.end())
        w(static_cast<Eigen::Index>(a)) = 1.0;
    if (w(0) == 0.0) return c;  // the lead must carry the unit
  }
  c.exponents = Eigen::VectorXd::Ones(x.cols());
  if (w.sum() == 1.0 && x.cols() > 1) {  // the lead alone: its regression on the others
    const Eigen::Index r = x.cols() - 1;
    const Eigen::MatrixXd Crr = C.bottomRightCorner(r, r);
    c.exponents.tail(r) = -Crr.completeOrthogonalDecomposition().solve(C.col(0).tail(r));
  } else if (x.cols() > 1) {
    const Eigen::VectorXd y = C.completeOrthogonalDecomposition().solve(w);
    c.exponents = y / w.dot(y);
  }
  const Eigen::VectorXd z = x * c.exponents;  // ln of the product at each sample
  const std::vector<double> v(z.data(), z.data() + z.size());
  c.median = std::exp(quantile(v, 0.5));
  c.lower95 = std::exp(quantile(v, 0.025));
  c.upper95 = std::exp(quantile(v, 0.975));
  c.relative_half_width95 = std::sqrt(c.upper95 / c.lower95) - 1.0;
  char buf[96];
  for (std::size_t a = 0; a < c.names.size(); ++a) {
    const double p = c.exponents(static_cast<Eigen::Index>(a));
    if (c.linear[a])
      std::snprintf(buf, sizeof buf, "%sexp(%.3g %s)", a ? " x " : "", p, c.names[a].c_str());
    else
      std::snprintf(buf, sizeof buf, "%s%s^%.3g", a ? " x " : "", c.names[a].c_str(), p);
    c.text += buf;
  }
  std::snprintf(buf, sizeof buf, " = %.4g (95 %%: %.4g .. %.4g), +-%.3g %%", c.median, c.lower95, c.upper95,
                100.0 * c.relative_half_width95);
  c.text += buf;
  c.ok = true;
  return c;
}

PosteriorSummary summarise_posterior(const Eigen::MatrixXd& coded, const std::vector<doe::Factor>& factors,
                                     const SummaryOptions& o) {
  const Eigen::Index n = coded.rows(), d = coded.cols();
  if (static_cast<std::size_t>(d) != factors.size())
    throw std::invalid_argument("posterior summary: " + std::to_string(d) + " sample columns for " +
                                std::to_string(factors.size()) + " factors");
  if (n < 2) throw std::invalid_argument("posterior summary: " + std::to_string(n) + " samples; need at least 2");
  if (o.prior_samples < 100) throw std::invalid_argument("posterior summary: SummaryOptions.prior_samples must be >= 100");
  PosteriorSummary s;
  for (Eigen::Index j = 0; j < d; ++j) {
    const doe::Factor& f = factors[static_cast<std::size_t>(j)];
    const std::vector<double> u = column(coded, j);
    ParameterSummary p;
    p.name = f.name;
    // Quantiles commute with the monotone coding, so they are taken in coded units and mapped.
    const double lo = quantile(u, 0.025), hi = quantile(u, 0.975);
    p.median = doe::to_natural(f, quantile(u, 0.5));
    p.lower95 = doe::to_natural(f, lo);
    p.upper95 = doe::to_natural(f, hi);
    double sum = 0.0;
    for (double v : u) sum += doe::to_natural(f, v);
    p.mean = sum / static_cast<double>(n);
    p.prior_fraction = (hi - lo) / 2.0;
    p.not_identified = p.prior_fraction >= o.unidentified_fraction;
    s.parameters.push_back(p);
    if (f.low > 0.0) s.log_parameters.push_back(static_cast<int>(j));
  }
  const Eigen::MatrixXd c = coded.rowwise() - coded.colwise().mean();
  const Eigen::MatrixXd C = c.transpose() * c / static_cast<double>(n - 1);
  const Eigen::VectorXd inv_sd = C.diagonal().cwiseSqrt().cwiseInverse();
  s.correlation = inv_sd.asDiagonal() * C * inv_sd.asDiagonal();
  s.directions = principal_directions(coded, factors, s.log_parameters, o);
  for (const CombinationRequest& q : o.combinations) s.combinations.push_back(best_combination(coded, factors, q));
  return s;
}

TargetInformation target_information(const std::vector<TargetModel>& targets, const Eigen::VectorXd& mode) {
  const Eigen::Index K = static_cast<Eigen::Index>(targets.size()), d = mode.size();
  TargetInformation t;
  t.sensitivity.resize(K, d);
  t.variance_reduction.resize(K, d);
  // The uniform box prior as a Gaussian of the same variance (1/3 per coded coordinate).
  Eigen::MatrixXd F = 3.0 * Eigen::MatrixXd::Identity(d, d);
  std::vector<Eigen::MatrixXd> Fk;
  for (const TargetModel& m : targets) {
    const GpPrediction p = m.emulator->predict(mode);
    const double v = m.measured_se * m.measured_se + p.latent_variance + (m.batch_variance ? m.batch_variance(mode) : 0.0);
    const Eigen::VectorXd g = m.emulator->mean_gradient(mode);
    t.sensitivity.row(static_cast<Eigen::Index>(Fk.size())) = g.cwiseAbs().transpose() / std::sqrt(v);
    Fk.push_back(g * g.transpose() / v);
    F += Fk.back();
  }
  const Eigen::VectorXd var_all = F.ldlt().solve(Eigen::MatrixXd::Identity(d, d)).diagonal();
  for (Eigen::Index k = 0; k < K; ++k) {
    const Eigen::VectorXd var_without = (F - Fk[static_cast<std::size_t>(k)]).ldlt().solve(Eigen::MatrixXd::Identity(d, d)).diagonal();
    t.variance_reduction.row(k) = (1.0 - var_all.array() / var_without.array()).matrix().transpose();
  }
  return t;
}

}  // namespace bpmcal::calib
