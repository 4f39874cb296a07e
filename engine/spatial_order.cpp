#include "engine/spatial_order.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

namespace bpmcal::engine {

namespace {
// Spreads the low 21 bits of v so that two zero bits separate each.
std::uint64_t spread3(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}
}  // namespace

std::vector<std::uint32_t> morton_order(const std::vector<Vec3>& positions, double cell) {
  const std::size_t n = positions.size();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  for (const Vec3& p : positions) lo = lo.cwiseMin(p);
  std::vector<std::uint64_t> code(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 c = (positions[k] - lo) / cell;
    code[k] = spread3(static_cast<std::uint64_t>(c.x())) |
              spread3(static_cast<std::uint64_t>(c.y())) << 1 |
              spread3(static_cast<std::uint64_t>(c.z())) << 2;
  }
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return code[a] < code[b]; });
  return order;
}

}  // namespace bpmcal::engine
