#pragma once
// A cache-friendly order for spheres: sort by the Morton (Z-order) code of the cell a centre
// falls in, so that spheres close in space are close in memory and the contact stage streams
// through neighbouring data. Applied once when a scene is loaded (World indices are stable for
// its life; the user-facing ids travel with the spheres).
#include <cstdint>
#include <vector>

#include "engine/spheres.hpp"

namespace bpmcal::engine {

// Permutation p such that positions[p[0]], positions[p[1]], ... follow the Morton curve on a
// grid of `cell` (m). Ties keep the input order (stable).
std::vector<std::uint32_t> morton_order(const std::vector<Vec3>& positions, double cell);

// Cuthill–McKee order of the neighbour graph (spheres i, j joined when their centres are closer
// than r_i + r_j + margin): a breadth-first sweep from a pseudo-peripheral sphere of each
// connected group (George & Liu 1979), each sphere's unvisited neighbours taken by ascending
// degree. Every pair's two spheres then lie within about two sweep levels of each other in the
// order (a few thousand spheres for a bed of 100,000, N^(2/3)), where the Morton order leaves a
// tail of pairs split across its curve's folds; each group is contiguous, and the groups follow
// the Morton order of their first sphere. Ties go by Morton rank on a grid of `cell` (m), so the
// order is a pure function of the input.
std::vector<std::uint32_t> neighbour_order(const std::vector<Vec3>& positions,
                                           const std::vector<double>& radius, double margin,
                                           double cell);

}  // namespace bpmcal::engine
