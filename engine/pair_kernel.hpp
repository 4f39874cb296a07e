#pragma once
// The sphere-sphere Hertz–Mindlin stage in batches (the step's hot loop). The law is exactly
// hertz_mindlin.hpp's (the same operations in the same order, so results agree with it to the
// last bit up to the compiler's choice of instructions): this file only reorganises the work
// so that the arithmetic vectorises. A filter appends the touching pairs to a batch without a
// branch on the outcome, a gather stages their inputs in structure-of-arrays form, a
// straight-line loop (hertz_mindlin_lane.hpp, branches turned into selects) computes the forces
// for the whole batch, and a scalar pass writes them back. R* and m* (thesis Eq. 5-6) come from
// the spheres' radii and inverse masses, so the list keeps no per-pair constants. The batch
// function is compiled for AVX-512, AVX2 and the baseline and picked at run time; with
// floating-point contraction off (engine/CMakeLists.txt) every variant gives identical bits.
#include <array>
#include <cstddef>
#include <cstdint>

#include "engine/material.hpp"
#include "engine/spheres.hpp"

namespace bpmcal::engine {

struct PairKernelArgs {
  const Vec3* x;
  const Vec3* v;
  const Vec3* w;
  const double* radius;
  const std::uint32_t* pi;
  const std::uint32_t* pj;
  const double* inv_mass;          // 0 for a fixed sphere (1/kg)
  const std::uint32_t* material;   // each sphere's index into the material table
  std::size_t materials;           // the table's size: pair (a, b) is table[a * materials + b]
  const PairConstants* table;
  std::uint8_t* flags;
  Vec3* shear;
  Vec3* damping;
  double dt;
  bool rolling;  // any material pair with rolling friction
  // Each touching pair adds its loads straight to the spheres' f and t (which the caller has
  // zeroed): the contributions reach every sphere in the order the pairs are visited.
  Vec3* f;
  Vec3* t;
  // Only the pairs whose j lies in [j_begin, j_end) are visited (stage_contacts's passes).
  std::uint32_t j_begin = 0;
  std::uint32_t j_end = 0xffffffffu;
  // When set, the pairs visited are index[begin .. end) (ascending) instead of [begin, end).
  const std::uint32_t* index = nullptr;
  // The sphere count, which bounds the look-ahead prefetch of x and radius; 0 turns it off.
  std::uint32_t spheres = 0;
};

// Forces of the pairs in [begin, end) (or index[begin .. end)) whose j is in [a.j_begin, a.j_end), added to a.f and a.t;
// returns elastic energy (J), damping loss (J), friction loss (J) and the touching count, summed
// in pair order.
std::array<double, 4> pair_forces(const PairKernelArgs& a, long begin, long end);

}  // namespace bpmcal::engine
