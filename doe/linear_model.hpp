#pragma once
// Least-squares fit of a polynomial model in coded units with a rank check.
//
// Columns enter in order (intercept, block contrasts, optional centre-point indicator for the
// curvature test, candidate terms lowest order first); a column is kept only when it is not a linear combination of
// those already kept (Gram-Schmidt residual below 1e-9 of its norm). A rejected term is
// reported with the kept columns it is aliased with and the coefficients of that combination
// ("BC = +1 AE" in a regular fraction, "B^2 = +1 A^2" in a two-level design with centre
// points), instead of being estimated as nonsense.
//   beta = (X'X)^-1 X'y,  se_j = sqrt(MSE [(X'X)^-1]_jj),  t_j = beta_j / se_j
//   leverage h_ii = x_i' (X'X)^-1 x_i,  PRESS = sum (e_i / (1 - h_ii))^2
//   R^2 = 1 - SSE/SST, adj R^2 = 1 - (SSE/df_E)/(SST/(n-1)), pred R^2 = 1 - PRESS/SST
// (Montgomery 2013, ch. 10; Myers, Montgomery & Anderson-Cook 2016, section 2.7).
#include <Eigen/Dense>
#include <string>
#include <utility>
#include <vector>

#include "doe/model_terms.hpp"

namespace bpmcal::doe {

enum class ColumnKind { intercept, block, term, curvature };

struct ModelColumn {
  ColumnKind kind;
  std::string label;
  Term term;  // ColumnKind::term only
};

struct AliasedTerm {
  std::string term;
  std::vector<std::pair<std::string, double>> aliases;  // kept column, coefficient
};

struct FitRequest {
  Eigen::MatrixXd coded;      // runs x k
  Eigen::VectorXd y;          // response per run
  std::vector<int> block;     // per run (empty or all equal: no block columns)
  std::vector<Term> terms;    // candidate terms
  std::vector<bool> center;   // per run: centre point (used for the curvature column)
  bool curvature = false;     // add the centre-point indicator (Montgomery section 6.8)
};

struct LinearFit {
  std::vector<ModelColumn> columns;  // kept columns, in order
  std::vector<AliasedTerm> aliased;  // rejected candidates
  Eigen::MatrixXd X;
  Eigen::VectorXd y, beta, fitted, residuals, leverage, se, t, p;
  Eigen::MatrixXd xtx_inv;
  int n = 0, df_error = 0;
  double sse = 0, sst = 0, mse = 0, r2 = 0, r2_adj = 0, r2_pred = 0, press = 0;

  // Prediction at coded point x (block contrasts and curvature indicator at 0).
  double predict(const Eigen::VectorXd& x) const;
};

LinearFit fit_linear_model(const FitRequest& r);

// SSE of the same data refitted without the kept columns in `drop` (extra sum of squares).
double sse_without(const LinearFit& f, const std::vector<int>& drop);

}  // namespace bpmcal::doe
