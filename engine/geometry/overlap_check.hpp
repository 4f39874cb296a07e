#pragma once
// Overlap checks for sphere sets (packings, cluster templates): pairs whose overlap exceeds a
// tolerance relative to the smaller radius, found with a cell grid in O(N).
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace bpmcal::engine {

struct Overlap {
  std::size_t i = 0, j = 0;  // sphere indices, i < j (0-based)
  double depth = 0.0;        // r_i + r_j - |x_i - x_j| (m)
  double relative = 0.0;     // depth / min(r_i, r_j) (-)
};

// Every pair with relative overlap > tolerance, sorted by (i, j).
std::vector<Overlap> find_overlaps(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& r,
                                   double tolerance);
// Largest relative overlap over all pairs (0 when none touch).
double max_relative_overlap(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& r);

}  // namespace bpmcal::engine
