#pragma once
// The sphere-sphere Hertz–Mindlin stage in batches (the step's hot loop). The law is exactly
// hertz_mindlin.hpp's (the same operations in the same order, so results agree with it to the
// last bit up to the compiler's choice of instructions): this file only reorganises the work
// so that the arithmetic vectorises. A scalar pass finds the touching pairs of a batch and
// stages their inputs in structure-of-arrays form; a straight-line loop, branches turned into
// selects, computes the forces for the whole batch; a scalar pass writes them back. The batch
// function is compiled for AVX-512, AVX2 and the baseline and picked at run time; with
// floating-point contraction off (engine/CMakeLists.txt) every variant gives identical bits.
#include <array>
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
  const void* geometry;  // PairContacts::Geometry*
  const PairConstants* table;
  std::uint8_t* flags;
  Vec3* shear;
  Vec3* damping;
  void* load;  // PairContacts::Load*
  double dt;
  bool rolling;  // any material pair with rolling friction
  // When set (one thread), each touching pair adds its loads straight to the spheres' f and t,
  // which the caller has zeroed, instead of writing its load slot for the per-sphere gather:
  // the contributions reach every sphere in pair order, so the sums are the gather's bit for
  // bit (the gather also adds the zero loads of pairs not touching, but a round-to-nearest sum
  // that starts at +0.0 is never -0.0, so adding +0.0 changes nothing), and the load slots and
  // the gather's second pass over memory are saved.
  Vec3* f;
  Vec3* t;
};

// Forces of pairs [begin, end); returns elastic energy (J), damping loss (J), friction loss (J)
// and the touching count, summed in pair order.
std::array<double, 4> pair_forces(const PairKernelArgs& a, long begin, long end);

}  // namespace bpmcal::engine
