#include "doe/missing_runs.hpp"

#include <cmath>
#include <stdexcept>

#include "doe/linear_model.hpp"
#include "doe/model_terms.hpp"

namespace bpmcal::doe {

namespace {

// A centre run has every factor at coded 0 (the rule doe/analysis.cpp uses for its curvature term).
bool is_centre(const Design& d, int i) { return d.coded.row(i).cwiseAbs().maxCoeff() == 0.0; }

}  // namespace

MissingRunFill fill_missing_runs(const Design& d, const Eigen::VectorXd& y) {
  const int n = d.runs();
  if (y.size() != n) throw std::invalid_argument("fill_missing_runs: " + std::to_string(y.size()) +
                                                 " responses for a design of " + std::to_string(n) + " runs");
  MissingRunFill f;
  f.y = y;
  std::vector<int> seen;
  bool center_seen = false;
  for (int i = 0; i < n; ++i) {
    if (std::isfinite(y(i))) {
      seen.push_back(i);
      center_seen = center_seen || is_centre(d, i);
    } else {
      f.filled.push_back(i);
    }
  }
  if (f.filled.empty()) return f;
  if (seen.empty()) throw std::invalid_argument("fill_missing_runs: no observed run");

  const int m = static_cast<int>(seen.size());
  const int columns = 1 + d.k + (center_seen ? 1 : 0);
  if (m >= columns + 1) {
    FitRequest r;
    r.coded.resize(m, d.k);
    r.y.resize(m);
    for (int a = 0; a < m; ++a) {
      r.coded.row(a) = d.coded.row(seen[static_cast<std::size_t>(a)]);
      r.y(a) = y(seen[static_cast<std::size_t>(a)]);
      r.center.push_back(is_centre(d, seen[static_cast<std::size_t>(a)]));
    }
    for (int j = 0; j < d.k; ++j) r.terms.push_back(main_effect(d.k, j));
    r.curvature = center_seen;
    const LinearFit fit = fit_linear_model(r);
    // A main effect the observed runs cannot separate (the missing run was the only one that
    // did) is dropped by the rank check; its prediction would be arbitrary, so use the mean.
    int kept_terms = 0;
    for (const auto& c : fit.columns) kept_terms += c.kind == ColumnKind::term ? 1 : 0;
    if (kept_terms == d.k) {
      for (int i : f.filled) {
        const bool centre = is_centre(d, i);
        f.y(i) = fit.predict(d.coded.row(i).transpose());
        // predict() evaluates the curvature indicator at 0 (a factorial point); a missing
        // centre run takes the observed centre runs' level instead.
        if (centre && center_seen)
          for (std::size_t c = 0; c < fit.columns.size(); ++c)
            if (fit.columns[c].kind == ColumnKind::curvature) f.y(i) += fit.beta(static_cast<Eigen::Index>(c));
      }
      f.from_model = true;
      return f;
    }
  }
  double sum = 0.0;
  for (int i : seen) sum += y(i);
  for (int i : f.filled) f.y(i) = sum / m;
  return f;
}

}  // namespace bpmcal::doe
