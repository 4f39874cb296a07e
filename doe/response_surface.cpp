#include "doe/response_surface.hpp"

#include <cmath>

namespace bpmcal::doe {

std::optional<CanonicalAnalysis> canonical_analysis(const LinearFit& f, int k, double region) {
  CanonicalAnalysis c;
  c.b = Eigen::VectorXd::Zero(k);
  c.B = Eigen::MatrixXd::Zero(k, k);
  double b0 = 0.0;
  std::vector<bool> have_lin(static_cast<std::size_t>(k), false), have_sq(static_cast<std::size_t>(k), false);
  for (std::size_t j = 0; j < f.columns.size(); ++j) {
    const auto& col = f.columns[j];
    const double beta = f.beta(static_cast<Eigen::Index>(j));
    if (col.kind == ColumnKind::intercept) { b0 = beta; continue; }
    if (col.kind != ColumnKind::term) continue;
    std::vector<int> idx;
    int order = 0;
    for (int i = 0; i < k; ++i) {
      const int p = col.term.power[static_cast<std::size_t>(i)];
      order += p;
      for (int q = 0; q < p; ++q) idx.push_back(i);
    }
    if (order == 1) { c.b(idx[0]) = beta; have_lin[static_cast<std::size_t>(idx[0])] = true; }
    else if (order == 2 && idx[0] == idx[1]) { c.B(idx[0], idx[0]) = beta; have_sq[static_cast<std::size_t>(idx[0])] = true; }
    else if (order == 2) { c.B(idx[0], idx[1]) = c.B(idx[1], idx[0]) = beta / 2.0; }
    else return std::nullopt;  // higher-order terms: not a second-order surface
  }
  for (int i = 0; i < k; ++i)
    if (!have_lin[static_cast<std::size_t>(i)] || !have_sq[static_cast<std::size_t>(i)]) return std::nullopt;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(c.B);
  c.eigenvalues = es.eigenvalues();
  c.eigenvectors = es.eigenvectors();
  const double scale = c.eigenvalues.cwiseAbs().maxCoeff();
  bool ridge = false;
  for (int i = 0; i < k; ++i) ridge = ridge || std::fabs(c.eigenvalues(i)) < 1e-6 * std::max(scale, 1e-300);
  if (scale == 0.0 || ridge) {
    c.nature = "ridge";
    c.stationary = c.B.completeOrthogonalDecomposition().solve(-0.5 * c.b);
  } else {
    c.stationary = c.B.ldlt().solve(-0.5 * c.b);
    if (c.eigenvalues.maxCoeff() < 0) c.nature = "maximum";
    else if (c.eigenvalues.minCoeff() > 0) c.nature = "minimum";
    else c.nature = "saddle point";
  }
  c.predicted = b0 + 0.5 * c.stationary.dot(c.b);
  c.inside_region = c.stationary.cwiseAbs().maxCoeff() <= region + 1e-12;
  return c;
}

}  // namespace bpmcal::doe
