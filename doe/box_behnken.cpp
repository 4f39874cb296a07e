#include "doe/box_behnken.hpp"

#include "doe/design_error.hpp"

namespace bpmcal::doe {

Design box_behnken(int k, int center) {
  std::vector<std::vector<int>> blocks;
  if (k >= 3 && k <= 5) {
    for (int i = 0; i < k; ++i)
      for (int j = i + 1; j < k; ++j) blocks.push_back({i, j});
  } else if (k == 6) {
    blocks = {{0, 1, 3}, {1, 2, 4}, {2, 3, 5}, {0, 3, 4}, {1, 4, 5}, {0, 2, 5}};
  } else if (k == 7) {
    blocks = {{3, 4, 5}, {0, 5, 6}, {1, 4, 6}, {0, 1, 3}, {2, 3, 6}, {0, 2, 4}, {1, 2, 5}};
  } else {
    throw DesignError("Box-Behnken designs are available for 3..7 factors, not " + std::to_string(k));
  }
  if (center < 0) throw DesignError("number of centre points must be >= 0");
  int runs = 0;
  for (const auto& b : blocks) runs += 1 << b.size();
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(runs, k);
  int row = 0;
  for (const auto& b : blocks) {
    const int m2 = 1 << b.size();
    for (int i = 0; i < m2; ++i, ++row)
      for (std::size_t j = 0; j < b.size(); ++j) m(row, b[j]) = ((i >> j) & 1) ? 1.0 : -1.0;
  }
  Design d = make_design("bbd", std::move(m), PointType::edge);
  append_runs(d, Eigen::MatrixXd::Zero(center, k), PointType::center, 1);
  return d;
}

}  // namespace bpmcal::doe
