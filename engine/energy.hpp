#pragma once
// Energy account of a World (J). Conservation reads:
//   kinetic + rotational + gravity_potential + elastic + damping_loss + friction_loss
//     - wall_work  = constant
// (bond models add their own stored and released energies to `bond_elastic`, `bond_loss`).
namespace bpmcal::engine {

struct Energies {
  double kinetic = 0;          // translational 1/2 m v^2 (J)
  double rotational = 0;       // 1/2 I w^2 (J)
  double gravity_potential = 0;  // -m g.x (J)
  double elastic = 0;          // stored in Hertz–Mindlin contacts now (J)
  double damping_loss = 0;     // dissipated by contact damping since the start (J)
  double friction_loss = 0;    // dissipated by Coulomb slip since the start (J)
  double wall_work = 0;        // work done by moving walls on the spheres since the start (J)
  double bond_elastic = 0;     // stored in bonds now (J), set by a bond stage
  double bond_loss = 0;        // dissipated or released by bonds since the start (J)
  double cap_loss = 0;         // removed by the speed caps since the start (J)

  double total() const {
    return kinetic + rotational + gravity_potential + elastic + damping_loss + friction_loss -
           wall_work + bond_elastic + bond_loss + cap_loss;
  }
};

}  // namespace bpmcal::engine
