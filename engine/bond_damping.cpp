#include "engine/bond_damping.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/parallel_for.hpp"

namespace bpmcal::engine {

namespace {
double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }
}  // namespace

double apply_local_damping(Spheres& s, const Vec3& gravity, double alpha, double dt, int threads) {
  // The work summed per fixed chunk of spheres, then over the chunks in order: the same bits
  // for any thread count.
  constexpr std::size_t kChunk = 2048;
  const std::size_t n = s.size(), chunks = (n + kChunk - 1) / kChunk;
  std::vector<double> part(chunks, 0.0);
  Vec3* __restrict f = s.f.data();
  Vec3* __restrict t = s.t.data();
  const Vec3* __restrict v = s.v.data();
  const Vec3* __restrict w = s.w.data();
  const double* __restrict mass = s.mass.data();
  const double* __restrict im = s.inv_mass.data();
  const double* __restrict ii = s.inv_inertia.data();
  double* __restrict out = part.data();
  parallel_for(static_cast<long>(chunks), threads > 1 && chunks > 1 ? threads : 1, [=](long c) {
    double work = 0.0;
    const std::size_t end = std::min(n, (static_cast<std::size_t>(c) + 1) * kChunk);
    for (std::size_t k = static_cast<std::size_t>(c) * kChunk; k < end; ++k) {
      if (im[k] > 0.0) {
        const Vec3 total = f[k] + mass[k] * gravity;
        for (int q = 0; q < 3; ++q) {
          const double fd = -alpha * std::abs(total[q]) * sign(v[k][q]);
          f[k][q] += fd;
          work -= fd * v[k][q] * dt;
        }
      }
      if (ii[k] > 0.0) {
        for (int q = 0; q < 3; ++q) {
          const double md = -alpha * std::abs(t[k][q]) * sign(w[k][q]);
          t[k][q] += md;
          work -= md * w[k][q] * dt;
        }
      }
    }
    out[c] = work;
  });
  double work = 0.0;
  for (double x : part) work += x;
  return work;
}

void install_local_damping(World& w, double alpha) {
  Stage stage;
  stage.name = "local_damping";
  stage.in_initial_forces = false;
  stage.run = [alpha](World& world) {
    world.energy.damping_loss +=
        apply_local_damping(world.spheres, world.params.gravity, alpha, world.dt,
                            world.spheres.size() > 2000 ? world.params.threads : 1);
  };
  w.add_stage(w.find_stage("bonds") ? "bonds" : "contacts", std::move(stage));
}

}  // namespace bpmcal::engine
