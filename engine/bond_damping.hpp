#pragma once
// Local non-viscous damping (Cundall 1987; the damping Potyondy & Cundall 2004 use in PFC, with
// alpha = 0.7 there) for quasi-static bonded tests: each component of the unbalanced
// force and moment on a sphere is reduced by alpha |F_k| in the direction opposing its velocity,
//   F_k <- F_k - alpha |F_k| sign(v_k),   M_k <- M_k - alpha |M_k| sign(w_k).
// It vanishes at equilibrium (F = 0), so a damped static solution is the undamped one; it is not
// a physical loss and is off by default. The unbalanced force includes gravity (m g), which the
// integrator adds later; here it is added for the magnitude only.
//
// The bond's own viscous dashpots are BondParams::damping_ratio (parallel_bond.hpp).
#include "engine/world.hpp"

namespace bpmcal::engine {

// Applies the damping to s.f and s.t in place; returns the power removed x dt (J), i.e. the
// work of the damping forces over the step at the current (mid-step) velocities. `threads`
// OpenMP threads (the result does not depend on it).
double apply_local_damping(Spheres& s, const Vec3& gravity, double alpha, double dt, int threads = 1);

// Inserts a stage "local_damping" after "bonds" (or after "contacts" without bonds), booking
// its losses in World::energy.damping_loss. alpha in [0, 1).
void install_local_damping(World& w, double alpha);

}  // namespace bpmcal::engine
