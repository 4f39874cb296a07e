#include "doe/latin_hypercube.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "doe/design_error.hpp"
#include "doe/random.hpp"

namespace bpmcal::doe {

double min_pairwise_distance(const Eigen::MatrixXd& x) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < x.rows(); ++i)
    for (int j = i + 1; j < x.rows(); ++j) best = std::min(best, (x.row(i) - x.row(j)).norm());
  return best;
}

Design latin_hypercube(int k, const LhsOptions& o) {
  const int n = o.runs;
  if (k < 1) throw DesignError("a Latin hypercube needs at least one factor");
  if (n < 2) throw DesignError("a Latin hypercube needs at least 2 runs");
  Rng rng(o.seed);
  // strata(i, j): stratum of run i in factor j; offset(i, j): position inside the stratum.
  Eigen::MatrixXi strata(n, k);
  Eigen::MatrixXd offset(n, k);
  for (int j = 0; j < k; ++j) {
    std::vector<int> p(static_cast<std::size_t>(n));
    std::iota(p.begin(), p.end(), 0);
    rng.shuffle(p);
    for (int i = 0; i < n; ++i) strata(i, j) = p[static_cast<std::size_t>(i)];
  }
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < n; ++i) offset(strata(i, j), j) = rng.uniform01();  // per stratum, not per run
  auto value = [&](int i, int j) { return -1.0 + 2.0 * (strata(i, j) + offset(strata(i, j), j)) / n; };
  Eigen::MatrixXd x(n, k);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) x(i, j) = value(i, j);

  constexpr double p = 15.0;
  // Work in scaled distances to keep d^-p in range: divide by the stratum width.
  const double scale = n / 2.0;
  Eigen::MatrixXd e(n, n);  // e(i, j) = d_ij^-p
  auto term = [&](int a, int b) {
    const double d = (x.row(a) - x.row(b)).norm() * scale;
    return std::pow(std::max(d, 1e-12), -p);
  };
  double phi = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      e(i, j) = e(j, i) = term(i, j);
      phi += e(i, j);
    }
  const int iters = o.iterations >= 0 ? o.iterations : std::min(200000, 200 * n * k);
  std::vector<double> ea(static_cast<std::size_t>(n)), eb(static_cast<std::size_t>(n));
  for (int it = 0; it < iters; ++it) {
    const int j = static_cast<int>(rng.below(static_cast<std::uint64_t>(k)));
    const int a = static_cast<int>(rng.below(static_cast<std::uint64_t>(n)));
    int b = static_cast<int>(rng.below(static_cast<std::uint64_t>(n - 1)));
    if (b >= a) ++b;
    std::swap(strata(a, j), strata(b, j));
    x(a, j) = value(a, j);
    x(b, j) = value(b, j);
    double delta = 0.0;
    for (int i = 0; i < n; ++i) {
      if (i == a || i == b) continue;
      ea[static_cast<std::size_t>(i)] = term(a, i);
      eb[static_cast<std::size_t>(i)] = term(b, i);
      delta += ea[static_cast<std::size_t>(i)] - e(a, i) + eb[static_cast<std::size_t>(i)] - e(b, i);
    }
    if (delta < 0.0) {
      for (int i = 0; i < n; ++i) {
        if (i == a || i == b) continue;
        e(a, i) = e(i, a) = ea[static_cast<std::size_t>(i)];
        e(b, i) = e(i, b) = eb[static_cast<std::size_t>(i)];
      }
      phi += delta;
    } else {
      std::swap(strata(a, j), strata(b, j));
      x(a, j) = value(a, j);
      x(b, j) = value(b, j);
    }
  }
  Design d = make_design("lhs", std::move(x), PointType::lhs);
  d.notes.push_back("maximin Latin hypercube, seed " + std::to_string(o.seed) + ", " + std::to_string(iters) +
                    " swap attempts, min distance " + std::to_string(min_pairwise_distance(d.coded)) + " (coded)");
  return d;
}

}  // namespace bpmcal::doe
