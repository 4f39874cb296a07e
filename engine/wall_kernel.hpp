#pragma once
// The sphere-wall Hertz–Mindlin contacts in batches, as pair_kernel.hpp does for sphere pairs.
// A scalar pass finds, for each listed sphere, its gap to the wall (wall_proximity) and stages
// the touching ones; a straight-line loop, branches turned into selects, evaluates
// hertz_mindlin.hpp's law for the whole batch (the same operations in the same order, with the
// wall as body j: infinite mass and radius, so R* = r and m* = m, and no rolling torque on it);
// a scalar pass adds the rolling resistance and writes each entry's loads and energies. Every
// entry writes only its own slots, so the result does not depend on how the entries are split
// over threads, and it is bit for bit the result of calling hertz_mindlin() entry by entry.
#include <cstddef>
#include <cstdint>

#include "engine/contact_lists.hpp"
#include "engine/material.hpp"
#include "engine/spheres.hpp"
#include "engine/wall.hpp"

namespace bpmcal::engine {

struct WallKernelArgs {
  const Wall* wall;
  const Vec3* x;
  const Vec3* v;
  const Vec3* w;
  const double* radius;
  const double* mass;
  const double* inv_mass;  // 0: a fixed sphere, which walls do not load
  const std::uint32_t* material;
  const PairConstants* table;  // the material pair table, materials x materials
  std::size_t materials;
  double dt;  // (s)
};

// Contacts of the entries [begin, end) of c (one wall's list): c.touching, c.shear, c.damping,
// c.force, c.torque and c.energy are written for every entry in the range;
// entries not touching get zero shear and damping.
void wall_forces(const WallKernelArgs& a, WallContacts& c, long begin, long end);

}  // namespace bpmcal::engine
