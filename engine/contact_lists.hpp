#pragma once
// The contact lists the step keeps: the sphere-sphere Verlet list with each listed pair's
// persistent contact record, and per wall the spheres near it with theirs. A header of their own
// so that the kernels that read and write them (pair_kernel, wall_kernel) depend on the lists
// alone, not on the World above them; world.hpp owns how and when they are built.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/spheres.hpp"

namespace bpmcal::engine {

// The particle-particle Verlet list and the persistent contact record of each listed pair.
struct PairContacts {
  static constexpr std::uint8_t excluded = 1;  // bonded: Hertz–Mindlin does not act
  static constexpr std::uint8_t touching = 2;  // overlapping after the last contacts stage

  std::vector<std::uint32_t> i, j;   // i < j, sorted by (i, j)
  std::vector<Vec3> shear;           // tangential spring (m)
  std::vector<Vec3> damping;         // damping force on i at the last step (N), energy account
  std::vector<std::uint8_t> flags;
  // Energy of the last contacts stage summed per fixed chunk of pairs within each pass (in
  // order, so the totals do not depend on the thread count): elastic (J), damping loss (J),
  // friction loss (J), touching count, four numbers a chunk.
  std::vector<double> chunk_energy;
  // The passes of the contacts stage (stage_contacts), set when the list is built: with
  // split_pair = the first pair whose i >= split_sphere, pass A is pairs [0, split_pair) with
  // j < split_sphere, pass B pairs [split_pair, size()), pass C pairs [0, split_pair) with
  // j >= split_sphere. A and B touch disjoint spheres (they run in parallel); C runs after both.
  // A short list (split false) has pass A alone, over every pair.
  bool split = false;
  std::uint32_t split_sphere = 0;
  std::size_t split_pair = 0;
  // Pass C's pairs, so that it visits them alone instead of scanning pass A's range again: the
  // pairs k < split_pair with j >= split_sphere, ascending; those of the range's chunk c (of
  // kChunk pairs, the chunking of chunk_energy) are cross[cross_chunk[c] .. cross_chunk[c + 1]).
  std::vector<std::uint32_t> cross;
  std::vector<std::uint32_t> cross_chunk;

  std::size_t size() const { return i.size(); }
  long find(std::uint32_t a, std::uint32_t b) const;  // pair index, or -1
};

// Per wall, the spheres near enough to touch it before the next neighbour build.
struct WallContacts {
  std::vector<std::uint32_t> sphere;  // ascending
  std::vector<std::uint8_t> patch;    // wall patch (see wall_patch_count)
  std::vector<Vec3> shear;            // tangential spring (m)
  std::vector<Vec3> damping;          // damping force on the sphere at the last step (N)
  std::vector<std::uint8_t> touching;
  std::vector<Vec3> force, torque;    // on the sphere (N, N m)
  std::vector<Eigen::Vector3d> energy;
};

}  // namespace bpmcal::engine
