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

// The stability limit of velocity Verlet for the bonded body itself, dt_crit = 2 / omega_max,
// with omega_max^2 the largest eigenvalue of M^-1 K: K the stiffness of the intact bonds'
// springs linearised about the current positions (normal kn A along n, shear ks A at the bond
// centre with its levers l_i, l_j, bending kn I and twisting ks J; the stiffness of
// parallel_bond.hpp's force law, without the small geometric term of the loads already carried),
// M the spheres' masses and moments of inertia (fixed spheres take no part).
//
// omega_max^2 is found for each bonded body (connected set of intact bonds) by the Lanczos method
// (Golub & Van Loan, Matrix Computations, 4th ed., 10.1) on M^-1/2 K M^-1/2, matrix-free (one
// pass over the body's bonds a step), from a seeded start vector. The largest Ritz value
// converges from below and needs no full reorthogonalisation (Paige: lost orthogonality only
// repeats converged values); the iteration stops when it changes by less than 1e-10 relative or
// after `max_iterations`. The top of a packing's spectrum is a few modes localised at small,
// well-bonded spheres, so it converges fast: 38 steps on the 26 mm benchmark rock, 26 on the
// 40 mm ball. The per-sphere dt_s above is a Gershgorin-type bound, not the limit: there
// 2 / omega_max is 1.73 x sqrt(2) dt_s (the World's earlier estimate). Bond
// damping shrinks the limit by sqrt(1 + zeta^2) - zeta, as above.
struct BondModalStep {
  double dt = std::numeric_limits<double>::infinity();  // 2 / omega_max (s); infinite without bonds
  double omega_max = 0.0;                                // highest natural frequency (rad/s)
  int iterations = 0;                                    // Lanczos steps taken
};

BondModalStep bond_modal_time_step(const Spheres& s, const Bonds& bonds, const BondParams& p,
                                   int max_iterations = 120);

// The step to use: the smaller of fraction x Rayleigh step and the bond limit (s).
double combined_time_step(double rayleigh_dt, double rayleigh_fraction, const BondTimeStep& bond);

}  // namespace bpmcal::engine
