#include "doe/subset_selection.hpp"

namespace bpmcal::doe {

SubsetSelection select_columns(const Eigen::MatrixXd& S, double min_norm, int max_columns) {
  const auto p = static_cast<int>(S.cols());
  SubsetSelection r;
  Eigen::MatrixXd rest = S;  // columns with the chosen directions projected out
  std::vector<bool> taken(static_cast<std::size_t>(p), false);
  for (int j = 0; j < p; ++j) r.norm.push_back(S.col(j).norm());
  r.unique = r.norm;
  while (static_cast<int>(r.chosen.size()) < max_columns) {
    int best = -1;
    for (int j = 0; j < p; ++j)
      if (!taken[static_cast<std::size_t>(j)] && (best < 0 || rest.col(j).norm() > rest.col(best).norm())) best = j;
    if (best < 0) break;
    const double n = rest.col(best).norm();
    if (!(n >= min_norm) || n == 0.0) break;
    taken[static_cast<std::size_t>(best)] = true;
    r.chosen.push_back(best);
    r.unique[static_cast<std::size_t>(best)] = n;
    const Eigen::VectorXd q = rest.col(best) / n;
    // Modified Gram-Schmidt, twice (round-off).
    for (int pass = 0; pass < 2; ++pass)
      for (int j = 0; j < p; ++j)
        if (!taken[static_cast<std::size_t>(j)]) rest.col(j) -= q.dot(rest.col(j)) * q;
    rest.col(best).setZero();
  }
  for (int j = 0; j < p; ++j)
    if (!taken[static_cast<std::size_t>(j)]) r.unique[static_cast<std::size_t>(j)] = rest.col(j).norm();
  return r;
}

Eigen::MatrixXd left_out_compensation(const Eigen::MatrixXd& S, const std::vector<int>& chosen) {
  const auto p = S.cols();
  const auto a = static_cast<Eigen::Index>(chosen.size());
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(a, p);
  if (a == 0 || S.rows() == 0) return C;
  Eigen::MatrixXd SA(S.rows(), a);
  for (Eigen::Index c = 0; c < a; ++c) SA.col(c) = S.col(chosen[static_cast<std::size_t>(c)]);
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(SA);
  std::vector<bool> taken(static_cast<std::size_t>(p), false);
  for (int j : chosen) taken[static_cast<std::size_t>(j)] = true;
  for (Eigen::Index j = 0; j < p; ++j)
    if (!taken[static_cast<std::size_t>(j)]) C.col(j) = -cod.solve(S.col(j));
  return C;
}

}  // namespace bpmcal::doe
