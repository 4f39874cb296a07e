#include "calibration/calibrate/template_pruning.hpp"

#include <vector>

namespace bpmcal::calib {

ClusterTemplate prune_weakly_bonded(const ClusterTemplate& t, double contact_factor, int min_neighbours,
                                    int* removed) {
  const std::size_t n = t.size();
  std::vector<std::vector<std::size_t>> nb(n);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      if ((t.positions[a] - t.positions[b]).norm() < contact_factor * (t.radii[a] + t.radii[b])) {
        nb[a].push_back(b);
        nb[b].push_back(a);
      }
  std::vector<int> degree(n);
  for (std::size_t a = 0; a < n; ++a) degree[a] = static_cast<int>(nb[a].size());
  std::vector<bool> gone(n, false);
  std::vector<std::size_t> queue;
  for (std::size_t a = 0; a < n; ++a)
    if (degree[a] < min_neighbours) queue.push_back(a), gone[a] = true;
  while (!queue.empty()) {
    const std::size_t a = queue.back();
    queue.pop_back();
    for (std::size_t b : nb[a])
      if (!gone[b] && --degree[b] < min_neighbours) gone[b] = true, queue.push_back(b);
  }
  ClusterTemplate out;
  out.name = t.name;
  out.envelope_volume = t.envelope_volume;  // the rock is the same; only loose spheres go
  int count = 0;
  for (std::size_t a = 0; a < n; ++a) {
    if (gone[a]) {
      ++count;
      continue;
    }
    out.positions.push_back(t.positions[a]);
    out.radii.push_back(t.radii[a]);
  }
  if (removed) *removed = count;
  return out;
}

}  // namespace bpmcal::calib
