#pragma once
// O(N) pair search on a uniform cell grid: every pair (i < j) of spheres whose centres are
// closer than factor * (r_i + r_j) + margin, sorted by (i, j). Used for the Verlet neighbour
// list (factor 1, margin = skin) and by bond formation (factor slightly above 1, margin 0).
//
// Deterministic and independent of the thread count: one pass visits every pair of neighbouring
// cells once (j > i). On several threads it runs over chunks of 512 spheres, each chunk's pairs
// into its own list (joined in chunk order) and each thread's clearances into its own array
// (joined by their minimum), so the result is the one-thread result bit for bit.
#include <cstdint>
#include <vector>

#include "engine/spheres.hpp"

namespace bpmcal::engine {

struct PairIndexList {
  std::vector<std::uint32_t> i;  // first index, i < j
  std::vector<std::uint32_t> j;
  std::size_t size() const { return i.size(); }
};

// Only spheres with index in [0, n) take part (n = x.size() when all do).
//
// With `clearance` given, it also receives per sphere i a lower bound on
// min over the spheres j NOT listed with i of (|x_j - x_i| - factor (r_i + r_j)), which is at
// least `margin`: how far i is from every sphere outside its list (the neighbour list uses it to
// let a sphere that flies free move further before a rebuild, world.hpp).
void find_pairs(const std::vector<Vec3>& x, const std::vector<double>& radius, double factor,
                double margin, int threads, PairIndexList& out,
                std::vector<double>* clearance = nullptr);

// All touching-or-near pairs of a sphere store: shortcut for bond formation.
PairIndexList pairs_within(const Spheres& s, double factor, double margin = 0.0, int threads = 1);

}  // namespace bpmcal::engine
