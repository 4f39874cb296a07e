#pragma once
// A uniform cell grid over sphere centres for O(N) pair search: each sphere lands in one cell
// (a counting sort), and every pair closer than the cell size lies in the same or in adjacent
// cells. Pairs are visited in a fixed order (cell by cell, the 13 "forward" neighbour cells), so
// a Gauss–Seidel sweep over them is deterministic.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace bpmcal::engine {

class CellGrid {
public:
  // Bins `x` into cubes of edge >= `cell` (m) covering [lo, hi]; centres outside are clamped
  // into the border cells. The edge is enlarged if needed to keep at most ~max(8 N, 64) cells.
  void build(const std::vector<Eigen::Vector3d>& x, const Eigen::Vector3d& lo,
             const Eigen::Vector3d& hi, double cell);

  // Calls f(i, j) once for every unordered pair (i != j) in the same or adjacent cells.
  template <class F>
  void for_each_pair(F&& f) const {
    static constexpr int forward[13][3] = {{1, 0, 0},  {-1, 1, 0}, {0, 1, 0},  {1, 1, 0},  {-1, -1, 1},
                                           {0, -1, 1}, {1, -1, 1}, {-1, 0, 1}, {0, 0, 1},  {1, 0, 1},
                                           {-1, 1, 1}, {0, 1, 1},  {1, 1, 1}};
    for (int cz = 0; cz < n_[2]; ++cz)
      for (int cy = 0; cy < n_[1]; ++cy)
        for (int cx = 0; cx < n_[0]; ++cx) {
          const std::size_t c = flat(cx, cy, cz);
          const std::uint32_t b = start_[c], e = start_[c + 1];
          for (std::uint32_t a = b; a < e; ++a)
            for (std::uint32_t a2 = a + 1; a2 < e; ++a2) f(order_[a], order_[a2]);
          for (const auto& d : forward) {
            const int nx = cx + d[0], ny = cy + d[1], nz = cz + d[2];
            if (nx < 0 || ny < 0 || nz < 0 || nx >= n_[0] || ny >= n_[1] || nz >= n_[2]) continue;
            const std::size_t c2 = flat(nx, ny, nz);
            const std::uint32_t b2 = start_[c2], e2 = start_[c2 + 1];
            for (std::uint32_t a = b; a < e; ++a)
              for (std::uint32_t a2 = b2; a2 < e2; ++a2) f(order_[a], order_[a2]);
          }
        }
  }

  double cell_size() const { return h_; }

private:
  std::size_t flat(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * n_[1] + y) * n_[0] + x;
  }
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero();
  double h_ = 1.0;
  int n_[3] = {1, 1, 1};
  std::vector<std::uint32_t> start_;  // first index into order_ for each cell (+1 sentinel)
  std::vector<std::uint32_t> order_;  // sphere ids sorted by cell
};

}  // namespace bpmcal::engine
