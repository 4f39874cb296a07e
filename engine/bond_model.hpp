#pragma once
// Parallel bonds installed in a World (world.hpp): the glue between the bond kernel
// (parallel_bond.hpp) and the engine's step.
//
// install_bonds(world, ...) at t_bond (the world's current time):
//  - forms the bonds between spheres whose contact radii overlap (bond_formation.hpp);
//  - excludes every bonded pair from Hertz-Mindlin (World::exclude_pair): while bonded only the
//    bond acts; when it breaks, World::include_pair lets Hertz-Mindlin act again (thesis 2.2.5);
//  - inserts the stage "bonds" right after "contacts" (contacts overwrite f and t, bonds add);
//  - adds the bonded bodies' stability limit (bond_time_step.hpp) to World::time_step_limits.
// Call world.initialise() afterwards so that the step honours the bond limit. Bonds are
// stress-free at formation, so the stage is left out of the t = 0 force pass (an incremental
// model must not add an increment there).
//
// The stage books energy in World::energy: bond_elastic = energy stored in intact bonds now;
// bond_loss += energy released by the bonds that broke plus bond damping losses.
#include "engine/bond_formation.hpp"
#include "engine/bond_time_step.hpp"
#include "engine/parallel_bond.hpp"
#include "engine/world.hpp"

#include <memory>

namespace bpmcal::engine {

struct BondModel {
  Bonds bonds;
  BondParams params;
  double formed_at = 0.0;         // t_bond (s)
  double released_energy = 0.0;   // elastic energy lost with broken bonds, since formation (J)
  double damping_energy = 0.0;    // dissipated by bond damping, since formation (J)
};

// The stable-step limit the World receives: 2 / omega_max of the bonded bodies
// (bond_modal_time_step in bond_time_step.hpp), so that WorldParams::dt_fraction applies to it as
// to the Rayleigh step. It was once sqrt(2) x the per-sphere bound, 1.7 times
// smaller on the benchmark rocks (and not always below the limit: see bond_time_step_test).
double bond_critical_step(const Spheres& s, const BondModel& m);

// Forms bonds now and wires them into `w` (see above). The model is shared with the stage.
std::shared_ptr<BondModel> install_bonds(World& w, const BondFormationParams& formation,
                                         const BondParams& params,
                                         const BondPairFilter& filter = {});

// Wires an existing bond set (e.g. read from a cluster file) into `w`; its adjacency is rebuilt.
std::shared_ptr<BondModel> install_bonds(World& w, Bonds bonds, const BondParams& params);

}  // namespace bpmcal::engine
