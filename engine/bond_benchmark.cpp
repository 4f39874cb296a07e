#include "engine/bond_benchmark.hpp"

#include "engine/bond_model.hpp"

#include <algorithm>
#include <ctime>

namespace bpmcal::engine {

BondBenchmarkResult benchmark_bonded_body(const Spheres& start, double contact_factor, int steps,
                                          int runs) {
  BondBenchmarkResult out;
  std::vector<double> rates;
  for (int run = 0; run < std::max(1, runs); ++run) {
    World w;
    w.spheres = start;
    w.params.threads = 1;
    BondFormationParams fp;
    fp.contact_factor = contact_factor;
    fp.radius_multiplier = 1.0;
    const auto model = install_bonds(w, fp, BondParams{});
    w.params.dt = combined_time_step(w.rayleigh_time_step(), 0.2,
                                     bond_time_step(w.spheres, model->bonds, model->params));
    if (!w.initialise().ok) return out;
    w.advance(100);  // warm-up: caches, first neighbour build
    w.reset_stage_timers();
    const std::clock_t c0 = std::clock();
    if (!w.advance(static_cast<std::uint64_t>(steps)).ok) return out;
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    rates.push_back(static_cast<double>(w.spheres.size()) * steps / cpu);
    if (run == 0) {
      out.spheres = w.spheres.size();
      out.bonds = model->bonds.size();
      out.broken = model->bonds.broken_count();
      out.dt = w.dt;
      for (const Stage& s : w.stages) out.stage_us.emplace_back(s.name, 1e6 * s.seconds / steps);
    }
  }
  std::sort(rates.begin(), rates.end());
  out.particle_steps_per_s = rates[rates.size() / 2];
  return out;
}

}  // namespace bpmcal::engine
