#include "app/bench/bond_benchmark.hpp"

#include "engine/bond_model.hpp"
#include "engine/spatial_order.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <ctime>
#include <limits>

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

namespace {

// FNV-1a over raw bytes.
void digest_bytes(std::uint64_t& h, const void* data, std::size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < bytes; ++k) {
    h ^= p[k];
    h *= 1099511628211ull;
  }
}

template <class T>
void digest_vector(std::uint64_t& h, const std::vector<T>& v) {
  digest_bytes(h, v.data(), v.size() * sizeof(T));
}

}  // namespace

BedBenchmarkResult benchmark_bonded_bed(const Spheres& cluster, int copies, int steps,
                                        const std::vector<int>& threads) {
  BedBenchmarkResult out;
  // The cluster's box, and the copies side by side with a 2 % gap.
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t k = 0; k < cluster.size(); ++k) {
    lo = lo.cwiseMin(cluster.x[k] - Vec3::Constant(cluster.radius[k]));
    hi = hi.cwiseMax(cluster.x[k] + Vec3::Constant(cluster.radius[k]));
  }
  const Vec3 pitch = 1.02 * (hi - lo);
  Spheres bed;
  std::vector<std::uint32_t> owner;
  std::uint32_t copy = 0;
  for (int cz = 0; cz < copies; ++cz)
    for (int cy = 0; cy < copies; ++cy)
      for (int cx = 0; cx < copies; ++cx, ++copy) {
        const Vec3 shift(cx * pitch.x() - lo.x(), cy * pitch.y() - lo.y(), cz * pitch.z() - lo.z());
        for (std::size_t k = 0; k < cluster.size(); ++k) {
          bed.add(cluster.x[k] + shift, cluster.radius[k], 2630.0, 0, bed.size());
          owner.push_back(copy);
        }
      }
  const Vec3 top = Vec3(copies * pitch.x(), copies * pitch.y(), copies * pitch.z());
  {
    // a cache-friendly sphere order (as the protocols use)
    double rmax = 0.0;
    for (double r : bed.radius) rmax = std::max(rmax, r);
    Spheres sorted;
    std::vector<std::uint32_t> sorted_owner;
    for (std::uint32_t k : morton_order(bed.x, 2.0 * rmax)) {
      sorted.add(bed.x[k], bed.radius[k], 2630.0, 0, sorted.size());
      sorted_owner.push_back(owner[k]);
    }
    bed = std::move(sorted);
    owner = std::move(sorted_owner);
  }

  for (std::size_t run = 0; run < threads.size(); ++run) {
    World w;
    w.materials.clear();
    w.materials.add(Material::rock(), Interaction{0.5, 0.2, 0.0});
    w.spheres = bed;
    w.params.threads = std::max(1, threads[run]);
    w.params.gravity = Vec3(0.0, 0.0, -9.81);
    w.walls.push_back(Wall::infinite_plane(Vec3::Zero(), Vec3::UnitZ()));
    w.walls.push_back(Wall::infinite_plane(Vec3::Zero(), Vec3::UnitX()));
    w.walls.push_back(Wall::infinite_plane(Vec3::Zero(), Vec3::UnitY()));
    w.walls.push_back(Wall::infinite_plane(Vec3(top.x(), 0, 0), -Vec3::UnitX()));
    w.walls.push_back(Wall::infinite_plane(Vec3(0, top.y(), 0), -Vec3::UnitY()));
    Wall piston = Wall::infinite_plane(Vec3(0, 0, top.z()), -Vec3::UnitZ());
    piston.motion.kind = WallMotion::Kind::constant_velocity;
    piston.motion.velocity = Vec3(0.0, 0.0, -0.25);
    w.walls.push_back(piston);
    for (Wall& wl : w.walls) wl.material = 0;
    BondFormationParams fp;
    fp.contact_factor = 1.01;
    fp.radius_multiplier = 1.0;
    const auto model = install_bonds(w, fp, BondParams{}, [&owner](std::uint32_t a, std::uint32_t b) {
      return owner[a] == owner[b];
    });
    w.params.dt = combined_time_step(w.rayleigh_time_step(), 0.2,
                                     bond_time_step(w.spheres, model->bonds, model->params));
    if (!w.initialise().ok) return out;
    const auto t0 = std::chrono::steady_clock::now();
    if (!w.advance(static_cast<std::uint64_t>(steps)).ok) return out;
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    BedRun r;
    r.threads = w.params.threads;
    r.seconds = sec;
    r.particle_steps_per_s = static_cast<double>(w.spheres.size()) * steps / sec;
    r.broken = model->bonds.broken_count();
    r.contacts = w.contact_count;
    std::uint64_t h = 1469598103934665603ull;
    digest_vector(h, w.spheres.x);
    digest_vector(h, w.spheres.v);
    digest_vector(h, w.spheres.w);
    digest_vector(h, w.spheres.f);
    digest_vector(h, w.spheres.t);
    for (const auto* c : {&model->bonds.fn, &model->bonds.fsx, &model->bonds.fsy, &model->bonds.fsz,
                          &model->bonds.mt, &model->bonds.mbx, &model->bonds.mby, &model->bonds.mbz})
      digest_vector(h, *c);
    digest_vector(h, model->bonds.intact);
    const double e = w.energy.total();
    digest_bytes(h, &e, sizeof e);
    r.digest = h;
    out.runs.push_back(r);
    if (run == 0) {
      out.spheres = w.spheres.size();
      out.bonds = model->bonds.size();
      out.dt = w.dt;
      for (const Stage& s : w.stages) out.stage_us.emplace_back(s.name, 1e6 * s.seconds / steps);
    }
  }
  return out;
}

}  // namespace bpmcal::engine
