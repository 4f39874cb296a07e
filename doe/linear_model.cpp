#include "doe/linear_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "doe/design_error.hpp"
#include "doe/special_functions.hpp"

namespace bpmcal::doe {

double LinearFit::predict(const Eigen::VectorXd& x) const {
  double v = 0.0;
  for (std::size_t j = 0; j < columns.size(); ++j) {
    const auto& c = columns[j];
    double col = 0.0;
    if (c.kind == ColumnKind::intercept) col = 1.0;
    else if (c.kind == ColumnKind::term) {
      col = 1.0;
      for (std::size_t f = 0; f < c.term.power.size(); ++f)
        for (int q = 0; q < c.term.power[f]; ++q) col *= x(static_cast<Eigen::Index>(f));
    }
    v += beta(static_cast<Eigen::Index>(j)) * col;
  }
  return v;
}

namespace {

double fit_sse(const Eigen::MatrixXd& X, const Eigen::VectorXd& y) {
  if (X.cols() == 0) return y.squaredNorm();
  Eigen::VectorXd b = X.colPivHouseholderQr().solve(y);
  return (y - X * b).squaredNorm();
}

}  // namespace

double sse_without(const LinearFit& f, const std::vector<int>& drop) {
  std::vector<int> keep;
  for (int j = 0; j < static_cast<int>(f.columns.size()); ++j)
    if (std::find(drop.begin(), drop.end(), j) == drop.end()) keep.push_back(j);
  Eigen::MatrixXd X(f.n, static_cast<Eigen::Index>(keep.size()));
  for (std::size_t i = 0; i < keep.size(); ++i) X.col(static_cast<Eigen::Index>(i)) = f.X.col(keep[i]);
  return fit_sse(X, f.y);
}

LinearFit fit_linear_model(const FitRequest& r) {
  const int n = static_cast<int>(r.coded.rows());
  if (r.y.size() != n) throw DesignError("response has " + std::to_string(r.y.size()) + " values for " + std::to_string(n) + " runs");
  LinearFit f;
  f.n = n;
  f.y = r.y;

  std::vector<ModelColumn> cand;
  std::vector<Eigen::VectorXd> cols;
  cand.push_back({ColumnKind::intercept, "1", {}});
  cols.push_back(Eigen::VectorXd::Ones(n));
  if (!r.block.empty()) {
    std::map<int, int> counts;
    for (int b : r.block) ++counts[b];
    if (counts.size() > 1) {
      // Centred indicators of blocks 2..B: orthogonal to the intercept, and to every effect
      // that is balanced within blocks.
      bool first = true;
      for (const auto& [b, cnt] : counts) {
        if (first) { first = false; continue; }
        Eigen::VectorXd c(n);
        for (int i = 0; i < n; ++i) c(i) = (r.block[static_cast<std::size_t>(i)] == b ? 1.0 : 0.0) - static_cast<double>(cnt) / n;
        cand.push_back({ColumnKind::block, "block " + std::to_string(b), {}});
        cols.push_back(c);
      }
    }
  }
  // The centre-point indicator enters before the terms: product terms vanish at the centre and
  // are orthogonal to it, so their estimates do not change, while a defining word (constant on
  // the factorial runs) is then recognised as aliased with constant and curvature.
  if (r.curvature) {
    Eigen::VectorXd c(n);
    for (int i = 0; i < n; ++i) c(i) = r.center[static_cast<std::size_t>(i)] ? 1.0 : 0.0;
    cand.push_back({ColumnKind::curvature, "curvature", {}});
    cols.push_back(c);
  }
  for (const auto& t : r.terms) {
    cand.push_back({ColumnKind::term, term_label(t), t});
    cols.push_back(term_column(t, r.coded));
  }

  // Greedy rank check by modified Gram-Schmidt (twice, for orthogonality to round-off).
  std::vector<Eigen::VectorXd> q;
  std::vector<int> kept;
  for (std::size_t c = 0; c < cols.size(); ++c) {
    Eigen::VectorXd v = cols[c];
    const double norm0 = v.norm();
    if (norm0 == 0.0) {
      if (cand[c].kind == ColumnKind::term) f.aliased.push_back({cand[c].label, {}});
      continue;
    }
    for (int pass = 0; pass < 2; ++pass)
      for (const auto& u : q) v -= u.dot(v) * u;
    if (v.norm() <= 1e-9 * norm0) {
      if (cand[c].kind == ColumnKind::term) {
        // Express the rejected column in the kept ones.
        Eigen::MatrixXd K(n, static_cast<Eigen::Index>(kept.size()));
        for (std::size_t i = 0; i < kept.size(); ++i) K.col(static_cast<Eigen::Index>(i)) = cols[static_cast<std::size_t>(kept[i])];
        Eigen::VectorXd a = K.colPivHouseholderQr().solve(cols[c]);
        AliasedTerm at{cand[c].label, {}};
        for (std::size_t i = 0; i < kept.size(); ++i)
          if (std::fabs(a(static_cast<Eigen::Index>(i))) > 1e-8)
            at.aliases.push_back({cand[static_cast<std::size_t>(kept[i])].label, a(static_cast<Eigen::Index>(i))});
        f.aliased.push_back(at);
      }
      continue;
    }
    q.push_back(v / v.norm());
    kept.push_back(static_cast<int>(c));
  }

  const int p = static_cast<int>(kept.size());
  f.X.resize(n, p);
  for (int j = 0; j < p; ++j) {
    f.columns.push_back(cand[static_cast<std::size_t>(kept[static_cast<std::size_t>(j)])]);
    f.X.col(j) = cols[static_cast<std::size_t>(kept[static_cast<std::size_t>(j)])];
  }
  const Eigen::MatrixXd xtx = f.X.transpose() * f.X;
  f.xtx_inv = xtx.ldlt().solve(Eigen::MatrixXd::Identity(p, p));
  f.beta = f.xtx_inv * (f.X.transpose() * f.y);
  // Coefficients that are round-off of an exact zero (orthogonal designs) are set to zero so
  // that tables and JSON show 0 rather than 1e-16.
  const double yscale = f.y.cwiseAbs().maxCoeff();
  for (int j = 0; j < p; ++j)
    if (std::fabs(f.beta(j)) < 1e-13 * yscale) f.beta(j) = 0.0;
  f.fitted = f.X * f.beta;
  f.residuals = f.y - f.fitted;
  f.sse = f.residuals.squaredNorm();
  f.sst = (f.y.array() - f.y.mean()).square().sum();
  f.df_error = n - p;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  f.mse = f.df_error > 0 ? f.sse / f.df_error : nan;
  f.leverage.resize(n);
  for (int i = 0; i < n; ++i) f.leverage(i) = f.X.row(i) * f.xtx_inv * f.X.row(i).transpose();
  f.se.resize(p);
  f.t.resize(p);
  f.p.resize(p);
  for (int j = 0; j < p; ++j) {
    f.se(j) = f.df_error > 0 ? std::sqrt(f.mse * f.xtx_inv(j, j)) : nan;
    // An exact fit (se = 0) has no t statistic to report.
    f.t(j) = (f.df_error > 0 && f.se(j) > 0) ? f.beta(j) / f.se(j) : nan;
    f.p(j) = std::isnan(f.t(j)) ? nan : t_two_sided_p(f.t(j), f.df_error);
  }
  f.r2 = f.sst > 0 ? 1.0 - f.sse / f.sst : nan;
  f.r2_adj = (f.sst > 0 && f.df_error > 0) ? 1.0 - (f.sse / f.df_error) / (f.sst / (n - 1)) : nan;
  f.press = 0.0;
  bool press_ok = f.df_error > 0;
  for (int i = 0; i < n && press_ok; ++i) {
    const double one_minus_h = 1.0 - f.leverage(i);
    if (one_minus_h < 1e-10) { press_ok = false; break; }
    f.press += std::pow(f.residuals(i) / one_minus_h, 2);
  }
  if (!press_ok) f.press = nan;
  f.r2_pred = (press_ok && f.sst > 0) ? 1.0 - f.press / f.sst : nan;
  return f;
}

}  // namespace bpmcal::doe
