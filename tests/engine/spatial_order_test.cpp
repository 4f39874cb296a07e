// The sphere orders of engine/spatial_order.hpp: permutations, and the neighbour order's
// bandwidth (the largest index distance of a touching pair) against what breadth-first sweeps
// of a chain and a square lattice give exactly, where the Morton order's folds split pairs far
// apart.
#include "engine/spatial_order.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <random>

using namespace bpmcal::engine;

namespace {

// Spheres of radius 0.5 at unit spacing touch their lattice neighbours; diagonal ones are 0.41
// apart, beyond the margin of 0.1.
struct Layout {
  std::vector<Vec3> x;
  std::vector<std::pair<std::size_t, std::size_t>> touching;
};

Layout shuffled(Layout l, unsigned seed) {
  std::vector<std::size_t> p(l.x.size());
  for (std::size_t k = 0; k < p.size(); ++k) p[k] = k;
  std::mt19937 g(seed);
  std::shuffle(p.begin(), p.end(), g);
  std::vector<std::size_t> where(p.size());
  Layout out;
  for (std::size_t k = 0; k < p.size(); ++k) {
    out.x.push_back(l.x[p[k]]);
    where[p[k]] = k;
  }
  for (auto [a, b] : l.touching) out.touching.emplace_back(where[a], where[b]);
  return out;
}

Layout lattice(int n) {
  Layout l;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      l.x.emplace_back(a, b, 0.0);
      const std::size_t k = l.x.size() - 1;
      if (b > 0) l.touching.emplace_back(k - 1, k);
      if (a > 0) l.touching.emplace_back(k - static_cast<std::size_t>(n), k);
    }
  return l;
}

std::size_t bandwidth(const Layout& l, const std::vector<std::uint32_t>& order) {
  std::vector<std::size_t> pos(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) pos[order[k]] = k;
  std::size_t bw = 0;
  for (auto [a, b] : l.touching) bw = std::max(bw, pos[a] > pos[b] ? pos[a] - pos[b] : pos[b] - pos[a]);
  return bw;
}

bool is_permutation(std::vector<std::uint32_t> order, std::size_t n) {
  std::sort(order.begin(), order.end());
  for (std::size_t k = 0; k < order.size(); ++k)
    if (order[k] != k) return false;
  return order.size() == n;
}

}  // namespace

TEST_CASE("neighbour order: a square lattice within two sweep levels, Morton far wider", "[spatial_order]") {
  const int n = 32;
  const Layout l = shuffled(lattice(n), 7);
  const std::vector<double> r(l.x.size(), 0.5);
  const auto order = neighbour_order(l.x, r, 0.1, 1.0);
  REQUIRE(is_permutation(order, l.x.size()));
  // From a corner the sweep's levels are the anti-diagonals (at most n spheres), and a pair
  // joins two neighbouring levels: at most 2n - 1 apart.
  CHECK(bandwidth(l, order) <= static_cast<std::size_t>(2 * n - 1));
  // The Morton order splits the lattice's halves at its top fold: pairs across it lie hundreds
  // apart (342 here).
  const auto morton = morton_order(l.x, 1.0);
  REQUIRE(is_permutation(morton, l.x.size()));
  CHECK(bandwidth(l, morton) > static_cast<std::size_t>(n * n / 4));
  CHECK(neighbour_order(l.x, r, 0.1, 1.0) == order);  // a pure function of the input
}

TEST_CASE("neighbour order: a chain's spheres in chain order, whatever the input order", "[spatial_order]") {
  // A straight chain of 200 touching spheres, shuffled: a sweep from one end walks it.
  Layout chain;
  for (int k = 0; k < 200; ++k) {
    chain.x.emplace_back(k, 0.0, 0.0);
    if (k > 0) chain.touching.emplace_back(static_cast<std::size_t>(k - 1), static_cast<std::size_t>(k));
  }
  const Layout l = shuffled(chain, 3);
  const std::vector<double> r(l.x.size(), 0.5);
  const auto order = neighbour_order(l.x, r, 0.1, 1.0);
  REQUIRE(is_permutation(order, l.x.size()));
  CHECK(bandwidth(l, order) == 1);
}

TEST_CASE("neighbour order: separate groups each contiguous", "[spatial_order]") {
  // Three 8 x 8 lattices 5 apart, interleaved in the input.
  Layout all;
  for (int g = 0; g < 3; ++g)
    for (const Vec3& p : lattice(8).x) all.x.push_back(p + Vec3(13.0 * g, 0.0, 0.0));
  const Layout l = shuffled(all, 11);
  std::vector<int> group_of(l.x.size());
  for (std::size_t k = 0; k < l.x.size(); ++k) group_of[k] = static_cast<int>(l.x[k].x() / 13.0);
  const std::vector<double> r(l.x.size(), 0.5);
  const auto order = neighbour_order(l.x, r, 0.1, 1.0);
  REQUIRE(is_permutation(order, l.x.size()));
  int changes = 0;
  for (std::size_t k = 1; k < order.size(); ++k) changes += group_of[order[k]] != group_of[order[k - 1]];
  CHECK(changes == 2);
  CHECK(group_of[order.front()] == 0);  // groups by the Morton order of their first sphere
}
