#include "engine/spatial_order.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

#include "engine/pair_search.hpp"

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

std::vector<std::uint32_t> neighbour_order(const std::vector<Vec3>& positions,
                                           const std::vector<double>& radius, double margin,
                                           double cell) {
  const std::size_t n = positions.size();
  const std::vector<std::uint32_t> morton = morton_order(positions, cell);
  std::vector<std::uint32_t> rank(n);
  for (std::size_t k = 0; k < n; ++k) rank[morton[k]] = static_cast<std::uint32_t>(k);

  // The graph in compressed rows, each row by ascending (degree, Morton rank): the order in which
  // a sweep takes a sphere's neighbours.
  PairIndexList pairs;
  find_pairs(positions, radius, 1.0, margin, 1, pairs);
  std::vector<std::uint32_t> start(n + 1, 0);
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    ++start[pairs.i[p] + 1];
    ++start[pairs.j[p] + 1];
  }
  for (std::size_t k = 0; k < n; ++k) start[k + 1] += start[k];
  std::vector<std::uint32_t> adj(start[n]);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      adj[fill[pairs.i[p]]++] = pairs.j[p];
      adj[fill[pairs.j[p]]++] = pairs.i[p];
    }
  }
  const auto degree = [&](std::uint32_t k) { return start[k + 1] - start[k]; };
  for (std::size_t k = 0; k < n; ++k)
    std::sort(adj.begin() + start[k], adj.begin() + start[k + 1], [&](std::uint32_t a, std::uint32_t b) {
      return degree(a) != degree(b) ? degree(a) < degree(b) : rank[a] < rank[b];
    });

  // Breadth-first sweep from `root` over the unplaced spheres, into `out` (appended); returns the
  // number of levels. `mark` holds `stamp` for the spheres reached by this sweep.
  std::vector<std::uint32_t> mark(n, 0), level(n, 0);
  std::uint32_t stamp = 0;
  std::vector<char> placed(n, 0);
  const auto sweep = [&](std::uint32_t root, std::vector<std::uint32_t>& out) {
    ++stamp;
    const std::size_t first = out.size();
    out.push_back(root);
    mark[root] = stamp;
    level[root] = 0;
    for (std::size_t q = first; q < out.size(); ++q) {
      const std::uint32_t k = out[q];
      for (std::uint32_t e = start[k]; e < start[k + 1]; ++e) {
        const std::uint32_t m = adj[e];
        if (placed[m] || mark[m] == stamp) continue;
        mark[m] = stamp;
        level[m] = level[k] + 1;
        out.push_back(m);
      }
    }
    return level[out.back()] + 1;
  };

  std::vector<std::uint32_t> order, trial;
  order.reserve(n);
  for (const std::uint32_t seed : morton) {
    if (placed[seed]) continue;
    // George & Liu: sweep again from the lowest-degree sphere of the last level while that adds
    // levels; that sphere lies at one end of the group's longest path, about.
    std::uint32_t root = seed;
    trial.clear();
    std::uint32_t levels = sweep(root, trial);
    for (int round = 0; round < 8; ++round) {
      const std::uint32_t last = level[trial.back()];
      std::uint32_t best = trial.back();
      for (std::size_t q = trial.size(); q-- > 0 && level[trial[q]] == last;)
        if (degree(trial[q]) < degree(best) || (degree(trial[q]) == degree(best) && rank[trial[q]] < rank[best]))
          best = trial[q];
      trial.clear();
      const std::uint32_t more = sweep(best, trial);
      if (more <= levels) {
        trial.clear();
        sweep(root, trial);
        break;
      }
      root = best;
      levels = more;
    }
    for (const std::uint32_t k : trial) placed[k] = 1;
    order.insert(order.end(), trial.begin(), trial.end());
  }
  return order;
}

}  // namespace bpmcal::engine
