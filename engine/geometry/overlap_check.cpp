#include "engine/geometry/overlap_check.hpp"

#include <algorithm>
#include <cmath>

#include "engine/geometry/cell_grid.hpp"

namespace bpmcal::engine {

namespace {
template <class F>
void for_each_overlap(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& r, F&& f) {
  if (x.empty()) return;
  Eigen::Vector3d lo = x[0], hi = x[0];
  for (const auto& p : x) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double rmax = *std::max_element(r.begin(), r.end());
  CellGrid grid;
  grid.build(x, lo, hi, 2.0 * rmax * 1.0001);
  grid.for_each_pair([&](std::uint32_t i, std::uint32_t j) {
    const double sum = r[i] + r[j];
    const double d2 = (x[i] - x[j]).squaredNorm();
    if (d2 >= sum * sum) return;
    const double depth = sum - std::sqrt(d2);
    f(std::min(i, j), std::max(i, j), depth, depth / std::min(r[i], r[j]));
  });
}
}  // namespace

std::vector<Overlap> find_overlaps(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& r,
                                   double tolerance) {
  std::vector<Overlap> out;
  for_each_overlap(x, r, [&](std::size_t i, std::size_t j, double depth, double rel) {
    if (rel > tolerance) out.push_back({i, j, depth, rel});
  });
  std::sort(out.begin(), out.end(), [](const Overlap& a, const Overlap& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
  return out;
}

double max_relative_overlap(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& r) {
  double worst = 0.0;
  for_each_overlap(x, r, [&](std::size_t, std::size_t, double, double rel) { worst = std::max(worst, rel); });
  return worst;
}

}  // namespace bpmcal::engine
