#include "engine/bond_model.hpp"

#include <cmath>
#include <limits>

namespace bpmcal::engine {

double bond_critical_step(const Spheres& s, const BondModel& m) {
  return bond_modal_time_step(s, m.bonds, m.params).dt;
}

std::shared_ptr<BondModel> install_bonds(World& w, Bonds bonds, const BondParams& params) {
  auto m = std::make_shared<BondModel>();
  m->bonds = std::move(bonds);
  m->bonds.rebuild_adjacency(w.spheres.size());
  m->params = params;
  m->formed_at = w.time;
  for (std::size_t b = 0; b < m->bonds.size(); ++b)
    if (m->bonds.intact[b]) w.exclude_pair(m->bonds.i[b], m->bonds.j[b]);

  Stage stage;
  stage.name = "bonds";
  stage.in_initial_forces = false;
  stage.run = [m](World& world) {
    Bonds& bonds = m->bonds;
    const std::size_t before = bonds.breaks.size();
    // The state being evaluated belongs to the end of the step (predict has drifted x).
    const BondStepStats st =
        bond_stage(world.spheres, bonds, m->params, world.dt, world.time + world.dt,
                   world.params.threads);
    double released = 0.0;
    for (std::size_t k = before; k < bonds.breaks.size(); ++k) {
      const std::size_t b = bonds.breaks[k].bond;
      world.include_pair(bonds.i[b], bonds.j[b]);
      const BondSection sec = bond_section(bonds.radius[b]);
      const BondParams& p = m->params;
      released += bonds.fn[b] * bonds.fn[b] / (2.0 * p.kn * sec.area) +
                  bonds.shear_force(b).squaredNorm() / (2.0 * p.ks * sec.area) +
                  bonds.mt[b] * bonds.mt[b] / (2.0 * p.ks * sec.polar) +
                  bonds.bending_moment(b).squaredNorm() / (2.0 * p.kn * sec.inertia);
    }
    m->released_energy += released;
    m->damping_energy += st.dissipated;
    world.energy.bond_elastic = st.energy;
    world.energy.bond_loss = m->released_energy + m->damping_energy;
  };
  w.add_stage("contacts", std::move(stage));

  const std::weak_ptr<BondModel> weak = m;
  w.time_step_limits.push_back([weak](const World& world) {
    const auto model = weak.lock();
    return model ? bond_critical_step(world.spheres, *model) : std::numeric_limits<double>::infinity();
  });
  return m;
}

std::shared_ptr<BondModel> install_bonds(World& w, const BondFormationParams& formation,
                                         const BondParams& params, const BondPairFilter& filter) {
  return install_bonds(w, form_bonds(w.spheres, formation, filter), params);
}

}  // namespace bpmcal::engine
