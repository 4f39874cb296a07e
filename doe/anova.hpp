#pragma once
// Analysis of variance of a fitted model (Montgomery 2013, chs. 6 and 10).
//   term rows:    adjusted (partial) SS_j = beta_j^2 / [(X'X)^-1]_jj, 1 df; for an orthogonal
//                 design this is the classical contrast SS = N beta_j^2
//   blocks:       extra sum of squares of the block contrasts as a group
//   curvature:    the centre-point indicator's SS; for a 2^k with nC centre points it equals
//                 nF nC (ybar_F - ybar_C)^2 / (nF + nC)   (Montgomery eq. 6.30)
//   pure error:   sum over groups of identical runs (same coded point and block) of
//                 sum (y - ybar_group)^2, df = sum (n_g - 1)
//   lack of fit:  SSE - SS_PE on df_E - df_PE, tested against MS_PE
// Every F uses the residual mean square except lack of fit; p = P(F_{df, df_E} >= F).
#include <string>
#include <vector>

#include "doe/linear_model.hpp"

namespace bpmcal::doe {

struct AnovaRow {
  std::string source;
  double ss = 0;
  int df = 0;
  double ms = 0;
  double f = 0;  // NaN when not tested
  double p = 0;  // NaN when not tested
};

struct Anova {
  std::vector<AnovaRow> rows;  // model, blocks, terms, curvature, residual, lack of fit, pure error, total
  double ss_pure_error = 0;
  int df_pure_error = 0;
};

Anova anova(const LinearFit& f, const Eigen::MatrixXd& coded, const std::vector<int>& block);

}  // namespace bpmcal::doe
