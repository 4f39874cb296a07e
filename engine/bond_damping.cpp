#include "engine/bond_damping.hpp"

#include <cmath>

namespace bpmcal::engine {

namespace {
double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }
}  // namespace

double apply_local_damping(Spheres& s, const Vec3& gravity, double alpha, double dt) {
  double work = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (s.inv_mass[k] > 0.0) {
      const Vec3 total = s.f[k] + s.mass[k] * gravity;
      for (int c = 0; c < 3; ++c) {
        const double fd = -alpha * std::abs(total[c]) * sign(s.v[k][c]);
        s.f[k][c] += fd;
        work -= fd * s.v[k][c] * dt;
      }
    }
    if (s.inv_inertia[k] > 0.0) {
      for (int c = 0; c < 3; ++c) {
        const double md = -alpha * std::abs(s.t[k][c]) * sign(s.w[k][c]);
        s.t[k][c] += md;
        work -= md * s.w[k][c] * dt;
      }
    }
  }
  return work;
}

void install_local_damping(World& w, double alpha) {
  Stage stage;
  stage.name = "local_damping";
  stage.in_initial_forces = false;
  stage.run = [alpha](World& world) {
    world.energy.damping_loss +=
        apply_local_damping(world.spheres, world.params.gravity, alpha, world.dt);
  };
  w.add_stage(w.find_stage("bonds") ? "bonds" : "contacts", std::move(stage));
}

}  // namespace bpmcal::engine
