#include "doe/anova.hpp"

#include <cmath>
#include <limits>
#include <map>

#include "doe/special_functions.hpp"

namespace bpmcal::doe {

Anova anova(const LinearFit& f, const Eigen::MatrixXd& coded, const std::vector<int>& block) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Anova a;
  auto tested = [&](std::string source, double ss, int df, double ms_den, int df_den) {
    AnovaRow r{std::move(source), ss, df, df > 0 ? ss / df : nan, nan, nan};
    if (df > 0 && df_den > 0 && ms_den > 0) {
      r.f = r.ms / ms_den;
      r.p = f_sf(r.f, df, df_den);
    }
    return r;
  };

  std::vector<int> block_cols, term_cols;
  int curvature_col = -1;
  for (int j = 0; j < static_cast<int>(f.columns.size()); ++j) {
    const auto k = f.columns[static_cast<std::size_t>(j)].kind;
    if (k == ColumnKind::block) block_cols.push_back(j);
    else if (k == ColumnKind::term) term_cols.push_back(j);
    else if (k == ColumnKind::curvature) curvature_col = j;
  }
  const double mse = f.df_error > 0 ? f.mse : nan;
  if (!term_cols.empty()) {
    const double ss_model = sse_without(f, term_cols) - f.sse;
    a.rows.push_back(tested("Model", ss_model, static_cast<int>(term_cols.size()), mse, f.df_error));
  }
  if (!block_cols.empty())
    a.rows.push_back(tested("Blocks", sse_without(f, block_cols) - f.sse, static_cast<int>(block_cols.size()), mse, f.df_error));
  for (int j : term_cols) {
    const double b = f.beta(j);
    a.rows.push_back(tested(f.columns[static_cast<std::size_t>(j)].label, b * b / f.xtx_inv(j, j), 1, mse, f.df_error));
  }
  if (curvature_col >= 0) {
    const double b = f.beta(curvature_col);
    a.rows.push_back(tested("Curvature", b * b / f.xtx_inv(curvature_col, curvature_col), 1, mse, f.df_error));
  }
  a.rows.push_back({"Residual error", f.sse, f.df_error, f.df_error > 0 ? f.mse : nan, nan, nan});

  // Pure error from runs repeated at the same point within the same block.
  std::map<std::vector<long long>, std::vector<int>> groups;
  for (int i = 0; i < f.n; ++i) {
    std::vector<long long> key;
    for (int j = 0; j < coded.cols(); ++j) key.push_back(std::llround(coded(i, j) * 1e9));
    key.push_back(block.empty() ? 0 : block[static_cast<std::size_t>(i)]);
    groups[key].push_back(i);
  }
  for (const auto& [key, rows] : groups) {
    if (rows.size() < 2) continue;
    double mean = 0;
    for (int i : rows) mean += f.y(i);
    mean /= static_cast<double>(rows.size());
    for (int i : rows) a.ss_pure_error += (f.y(i) - mean) * (f.y(i) - mean);
    a.df_pure_error += static_cast<int>(rows.size()) - 1;
  }
  const int df_lof = f.df_error - a.df_pure_error;
  if (a.df_pure_error > 0 && df_lof > 0) {
    const double ms_pe = a.ss_pure_error / a.df_pure_error;
    a.rows.push_back(tested("Lack of fit", std::max(0.0, f.sse - a.ss_pure_error), df_lof, ms_pe, a.df_pure_error));
    a.rows.push_back({"Pure error", a.ss_pure_error, a.df_pure_error, ms_pe, nan, nan});
  }
  a.rows.push_back({"Total", f.sst, f.n - 1, nan, nan, nan});
  return a;
}

}  // namespace bpmcal::doe
