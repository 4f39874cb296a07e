#include "engine/geometry/cell_grid.hpp"

#include <algorithm>
#include <cmath>

namespace bpmcal::engine {

void CellGrid::build(const std::vector<Eigen::Vector3d>& x, const Eigen::Vector3d& lo,
                     const Eigen::Vector3d& hi, double cell) {
  lo_ = lo;
  const Eigen::Vector3d ext = (hi - lo).cwiseMax(1e-300);
  const double max_cells = std::max<double>(64.0, 8.0 * static_cast<double>(x.size()));
  h_ = std::max(cell, 1e-300);
  for (;;) {
    double total = 1.0;
    for (int d = 0; d < 3; ++d) total *= std::max(1.0, std::floor(ext[d] / h_));
    if (total <= max_cells) break;
    h_ *= 1.25;
  }
  for (int d = 0; d < 3; ++d) n_[d] = std::max(1, static_cast<int>(std::floor(ext[d] / h_)));
  // Cells span [lo, hi] exactly; with floor() above each cell edge is >= h_.
  const Eigen::Vector3d inv(n_[0] / ext[0], n_[1] / ext[1], n_[2] / ext[2]);
  const std::size_t ncell = static_cast<std::size_t>(n_[0]) * n_[1] * n_[2];
  std::vector<std::uint32_t> cell_of(x.size());
  start_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    int c[3];
    for (int d = 0; d < 3; ++d)
      c[d] = std::clamp(static_cast<int>(std::floor((x[i][d] - lo_[d]) * inv[d])), 0, n_[d] - 1);
    cell_of[i] = static_cast<std::uint32_t>(flat(c[0], c[1], c[2]));
    ++start_[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) start_[c + 1] += start_[c];
  order_.resize(x.size());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < x.size(); ++i) order_[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
}

}  // namespace bpmcal::engine
