#include "calibration/calibrate/regression_jacobian.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace bpmcal::calib {

namespace {

// The residual a plane is fitted to: log(1 + r) for a relative residual, r for a distance.
bool fit_value(double r, bool distance, double& y) {
  if (!std::isfinite(r)) return false;
  if (distance) {
    y = r;
    return true;
  }
  if (r <= -1.0) return false;
  y = std::log1p(r);
  return true;
}

}  // namespace

RegressionJacobian regression_jacobian(const std::vector<EvaluationResult>& history, const EvaluationResult& center,
                                       const std::vector<int>& active, const std::vector<bool>& distance,
                                       double radius) {
  RegressionJacobian out;
  out.radius = radius;
  const int p = static_cast<int>(active.size());
  const int m = static_cast<int>(center.targets.rows.size());
  if (p == 0 || m == 0 || static_cast<int>(distance.size()) != m) return out;
  std::vector<bool> is_active(center.coded.size(), false);
  for (int a : active) is_active[static_cast<std::size_t>(a)] = true;

  // The centre's residuals and standard errors (the scale of every point's residuals).
  std::vector<double> rc(static_cast<std::size_t>(m)), sc(static_cast<std::size_t>(m));
  for (int t = 0; t < m; ++t) {
    const TargetRow& row = center.targets.rows[static_cast<std::size_t>(t)];
    double y = 0.0;
    if (!fit_value(row.residual, distance[static_cast<std::size_t>(t)], y)) return out;
    rc[static_cast<std::size_t>(t)] = row.residual;
    sc[static_cast<std::size_t>(t)] = std::isfinite(row.se) && row.se > 0 ? row.se : 0.05;  // as SimulatedResiduals
  }

  std::vector<std::vector<double>> du, ys;
  for (const EvaluationResult& e : history) {
    if (e.coded.size() != center.coded.size() || e.targets.rows.size() != center.targets.rows.size()) continue;
    bool same_model = true;
    double d2 = 0.0;
    std::vector<double> d(static_cast<std::size_t>(p));
    for (std::size_t k = 0; k < e.coded.size(); ++k) {
      const double diff = e.coded[k] - center.coded[k];
      if (!is_active[k]) same_model = same_model && std::abs(diff) <= 1e-9;
    }
    if (!same_model) continue;
    for (int a = 0; a < p; ++a) {
      const double diff = e.coded[static_cast<std::size_t>(active[static_cast<std::size_t>(a)])] -
                          center.coded[static_cast<std::size_t>(active[static_cast<std::size_t>(a)])];
      d[static_cast<std::size_t>(a)] = diff;
      d2 += diff * diff;
    }
    if (std::sqrt(d2) > radius * (1.0 + 1e-12)) continue;
    std::vector<double> y(static_cast<std::size_t>(m));
    bool usable = true;
    for (int t = 0; t < m && usable; ++t)
      usable = fit_value(e.targets.rows[static_cast<std::size_t>(t)].residual, distance[static_cast<std::size_t>(t)],
                         y[static_cast<std::size_t>(t)]);
    if (!usable) continue;
    du.push_back(std::move(d));
    ys.push_back(std::move(y));
  }
  const int n = static_cast<int>(du.size());
  out.points = n;
  if (n < p + 2) return out;

  Eigen::MatrixXd X(n, p + 1);
  for (int i = 0; i < n; ++i) {
    X(i, 0) = 1.0;
    for (int a = 0; a < p; ++a) X(i, a + 1) = du[static_cast<std::size_t>(i)][static_cast<std::size_t>(a)];
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  if (qr.rank() < p + 1) return out;  // the points do not span every active direction

  out.jac.assign(static_cast<std::size_t>(m * p), 0.0);
  double ss = 0.0;
  for (int t = 0; t < m; ++t) {
    Eigen::VectorXd y(n);
    for (int i = 0; i < n; ++i) y(i) = ys[static_cast<std::size_t>(i)][static_cast<std::size_t>(t)];
    const Eigen::VectorXd b = qr.solve(y);
    const double s = sc[static_cast<std::size_t>(t)];
    const bool dist = distance[static_cast<std::size_t>(t)];
    // d r / du = (1 + r) d log(1 + r) / du at the centre (a distance was fitted as it is).
    const double scale = (dist ? 1.0 : 1.0 + rc[static_cast<std::size_t>(t)]) / s;
    for (int a = 0; a < p; ++a) out.jac[static_cast<std::size_t>(t * p + a)] = scale * b(a + 1);
    const Eigen::VectorXd res = y - X * b;
    ss += (dist ? 1.0 : (1.0 + rc[static_cast<std::size_t>(t)]) * (1.0 + rc[static_cast<std::size_t>(t)])) *
          res.squaredNorm() / (s * s);
  }
  out.jitter = n > p + 1 ? std::sqrt(ss / (static_cast<double>(m) * (n - p - 1))) : kNaN;
  out.ok = true;
  return out;
}

std::vector<double> with_larger_variances(const std::vector<double>& near, const std::vector<double>& region, int p) {
  std::vector<double> out = near;
  std::vector<double> scale(static_cast<std::size_t>(p), 1.0);
  for (int i = 0; i < p; ++i) {
    const double vn = near[static_cast<std::size_t>(i * p + i)], vg = region[static_cast<std::size_t>(i * p + i)];
    if (vn > 0 && vg > vn) scale[static_cast<std::size_t>(i)] = std::sqrt(vg / vn);
  }
  for (int i = 0; i < p; ++i)
    for (int j = 0; j < p; ++j)
      out[static_cast<std::size_t>(i * p + j)] *= scale[static_cast<std::size_t>(i)] * scale[static_cast<std::size_t>(j)];
  return out;
}

}  // namespace bpmcal::calib
