#pragma once
// The time-step limit set by bond stiffness. The Rayleigh step of the contacts alone is not enough
// for a bonded body: a small sphere glued to large ones sees stiff bond springs (the bench README:
// Yade's bonded 40 mm ball of 0.6-3 mm spheres lost its bonds at rest at 0.2 x Rayleigh).
//
// Per sphere (PFC's approach of a translational and a rotational stiffness per body):
//   k_t = sum over its intact bonds of (kn + ks) A,
//   k_r = sum of (kn I + ks J + ks A l^2),  l = distance from its centre to the bond centre
//         (the shear spring acting on the lever l is the stiffest rotational term for small spheres),
//   dt_s = min( sqrt(m / k_t), sqrt(I_s / k_r) ).
// Velocity Verlet is stable for dt < 2 / omega_max; Gershgorin's bound on the mass-scaled stiffness
// matrix gives omega_max^2 <= 2 max_s(k/m), so dt_s carries a margin of about sqrt(2) already.
// With bond damping ratio zeta the critical step shrinks by sqrt(1 + zeta^2) - zeta, applied too.
#include "engine/parallel_bond.hpp"

#include <cstddef>
#include <limits>

namespace bpmcal::engine {

struct BondTimeStep {
  double dt = std::numeric_limits<double>::infinity();  // limit (s); infinite without bonds
  std::size_t sphere = 0;                                // the limiting sphere
  bool rotational = false;                               // whether its rotational limit binds
};

BondTimeStep bond_time_step(const Spheres& s, const Bonds& bonds, const BondParams& p);

// The step to use: the smaller of fraction x Rayleigh step and the bond limit (s).
double combined_time_step(double rayleigh_dt, double rayleigh_fraction, const BondTimeStep& bond);

}  // namespace bpmcal::engine
