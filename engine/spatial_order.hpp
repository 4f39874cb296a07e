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

}  // namespace bpmcal::engine
