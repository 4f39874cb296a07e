#include "engine/world.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "engine/pair_kernel.hpp"
#include "engine/parallel_for.hpp"
#include "engine/time_step.hpp"
#include "engine/wall_kernel.hpp"

namespace bpmcal::engine {

namespace {

constexpr std::size_t kChunk = 2048;  // reduction chunk: fixed, so sums do not depend on threads

// Sums K quantities over items [0, n) in fixed chunks: each chunk's partial sum is computed in
// one thread in item order, then partials are added in chunk order.
template <int K, class F>
std::array<double, K> chunked_sum(std::size_t n, int threads, std::vector<double>& scratch, F f) {
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  if (scratch.size() < chunks * K) scratch.resize(chunks * K);
  const long nc = static_cast<long>(chunks);
  parallel_for(nc, threads > 1 && chunks > 1 ? threads : 1, [&](long c) {
    std::array<double, K> acc{};
    const std::size_t b = static_cast<std::size_t>(c) * kChunk;
    const std::size_t e = std::min(n, b + kChunk);
    for (std::size_t k = b; k < e; ++k) f(k, acc);
    for (int q = 0; q < K; ++q) scratch[static_cast<std::size_t>(c) * K + q] = acc[q];
  });
  std::array<double, K> total{};
  for (std::size_t c = 0; c < chunks; ++c)
    for (int q = 0; q < K; ++q) total[q] += scratch[c * K + q];
  return total;
}

bool par(const World& w, std::size_t n) { return w.params.threads > 1 && n > 2000; }

// Velocity Verlet's half kick of sphere k over h (s): v += h (f/m + g) for a free sphere,
// w += h t/I. Raw pointers, copied into the stage's lambdas: through the vectors' references
// every store would force the data pointers to be reloaded (the compiler cannot tell a Vec3 store
// from one to a vector's header).
struct HalfKick {
  Vec3* v;
  Vec3* w;
  const Vec3* f;
  const Vec3* t;
  const double* im;
  const double* ii;
  explicit HalfKick(Spheres& s)
      : v(s.v.data()), w(s.w.data()), f(s.f.data()), t(s.t.data()), im(s.inv_mass.data()),
        ii(s.inv_inertia.data()) {}
  void operator()(long k, double h, const Vec3& g) const {
    if (im[k] > 0.0) v[k] += h * (f[k] * im[k] + g);
    w[k] += h * ii[k] * t[k];
  }
};

}  // namespace

// ------------------------------------------------------------------------------------------
World::World() {
  stages = {
      {"predict", stage_predict, 0.0, false},
      {"neighbours", stage_neighbours, 0.0, false},
      {"contacts", stage_contacts, 0.0, true},
      {"walls", stage_walls, 0.0, true},
      {"integrate", stage_integrate, 0.0, false},
      {"record", stage_record, 0.0, false},
  };
}

void World::add_stage(const std::string& after, Stage stage) {
  auto it = std::find_if(stages.begin(), stages.end(),
                         [&](const Stage& s) { return s.name == after; });
  if (it != stages.end()) {
    stages.insert(it + 1, std::move(stage));
    return;
  }
  it = std::find_if(stages.begin(), stages.end(), [](const Stage& s) { return s.name == "walls"; });
  stages.insert(it, std::move(stage));
}

std::string stage_order_error(const std::vector<Stage>& stages) {
  std::size_t next = 0;  // the next of kStepStages expected
  for (const Stage& s : stages) {
    const auto core = std::find_if(kStepStages.begin(), kStepStages.end(),
                                   [&](const char* name) { return s.name == name; });
    if (core == kStepStages.end()) {
      // a force stage: after contacts (index 2) has run, before walls (3)
      if (next != 3) return "stage '" + s.name + "' runs outside contacts .. walls, where force stages belong";
      continue;
    }
    const auto k = static_cast<std::size_t>(core - kStepStages.begin());
    if (next == kStepStages.size()) return "stage '" + s.name + "' appears twice";
    if (k != next) return "stage '" + s.name + "' out of order: expected '" + kStepStages[next] + "'";
    ++next;
  }
  if (next != kStepStages.size()) return std::string("stage '") + kStepStages[next] + "' is missing";
  return {};
}

Stage* World::find_stage(const std::string& name) {
  for (Stage& s : stages)
    if (s.name == name) return &s;
  return nullptr;
}

void World::reset_stage_timers() {
  for (Stage& s : stages) s.seconds = 0.0;
}

void World::exclude_pair(std::uint32_t a, std::uint32_t b) {
  excluded_.insert(pair_key(a, b));
  const long k = pairs.find(a, b);
  if (k >= 0) {
    pairs.flags[k] = PairContacts::excluded;
    pairs.shear[k].setZero();
    pairs.damping[k].setZero();
  }
}

void World::include_pair(std::uint32_t a, std::uint32_t b) {
  excluded_.erase(pair_key(a, b));
  const long k = pairs.find(a, b);
  if (k >= 0) {
    pairs.flags[k] = 0;
    pairs.shear[k].setZero();
    pairs.damping[k].setZero();
  }
}

bool World::is_excluded(std::uint32_t a, std::uint32_t b) const {
  return excluded_.count(pair_key(a, b)) != 0;
}

double World::rayleigh_time_step() const { return rayleigh_critical_step(spheres, materials); }

double World::critical_time_step() const {
  double dt_c = rayleigh_time_step();
  for (const TimeStepLimit& lim : time_step_limits) dt_c = std::min(dt_c, lim(*this));
  return dt_c;
}

StepStatus World::initialise() {
  if (const std::string bad = stage_order_error(stages); !bad.empty()) {
    // A programmer error (a model inserted its stage in the wrong place): stop here rather than
    // compute forces that a later stage overwrites.
    std::fprintf(stderr, "bpmcal engine: the step's stages are out of order: %s\n", bad.c_str());
    std::abort();
  }
  status = {};
  if (params.threads < 1) params.threads = 1;
  double rmin = std::numeric_limits<double>::infinity();
  for (double r : spheres.radius) rmin = std::min(rmin, r);
  if (spheres.size() == 0) rmin = 1.0;
  skin = params.skin > 0.0 ? params.skin : 0.1 * rmin;

  const double dt_c = critical_time_step();
  if (params.dt > 0.0) {
    if (params.dt > dt_c) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "time step %.4g s is above the critical step %.4g s (Rayleigh step of the "
                    "smallest sphere and softest material, and any bond limit); use at most "
                    "%.4g s (0.2 x critical is usual)",
                    params.dt, dt_c, dt_c);
      status = {false, step_count, -1, buf};
      return status;
    }
    dt = params.dt;
  } else {
    dt = params.dt_fraction * dt_c;
  }

  // The speed scale of the scene: initial speeds, wall speeds and the free-fall speed over the
  // scene's height. Far above it nothing physical is happening.
  double vscale = 1.0;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t k = 0; k < spheres.size(); ++k) {
    vscale = std::max(vscale, spheres.v[k].norm());
    lo = lo.cwiseMin(spheres.x[k]);
    hi = hi.cwiseMax(spheres.x[k]);
  }
  for (const Wall& wl : walls) {
    vscale = std::max(vscale, wl.motion.velocity.norm());
    const std::vector<double>& ts = wl.motion.times;
    for (std::size_t k = 0; k < ts.size(); ++k) {
      vscale = std::max(vscale, wl.motion.velocity_at(ts[k]).norm());
      if (k + 1 < ts.size())
        vscale = std::max(vscale, wl.motion.velocity_at(0.5 * (ts[k] + ts[k + 1])).norm());
    }
  }
  if (spheres.size() > 0)
    vscale = std::max(vscale, std::sqrt(2.0 * params.gravity.norm() * (hi - lo).norm()));
  blowup_speed = params.blowup_speed > 0.0 ? params.blowup_speed : 100.0 * vscale;

  for (Wall& wl : walls) {
    wl.displacement = wl.motion.displacement(time);
    wl.velocity = wl.motion.velocity_at(time);
  }
  rebuild_requested = true;
  build_neighbours(*this);
  compute_forces(*this);
  stage_record(*this);
  energy.damping_loss = energy.friction_loss = 0.0;
  return status;
}

StepStatus World::step() {
  assert(stage_order_error(stages).empty());  // checked for good by initialise()
  for (Stage& s : stages) {
    const auto t0 = std::chrono::steady_clock::now();
    s.run(*this);
    s.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return status;
}

StepStatus World::advance(std::uint64_t steps) {
  for (std::uint64_t k = 0; k < steps; ++k) {
    const StepStatus s = step();
    if (!s.ok) return s;
  }
  return status;
}

void compute_forces(World& w) {
  for (Stage& s : w.stages)
    if (s.in_initial_forces) s.run(w);
}

double gravity_potential(const World& w) {
  double e = 0.0;
  for (std::size_t k = 0; k < w.spheres.size(); ++k)
    if (w.spheres.inv_mass[k] > 0.0) e -= w.spheres.mass[k] * w.params.gravity.dot(w.spheres.x[k]);
  return e;
}

// ------------------------------------------------------------------------------------------
void stage_predict(World& w) {
  Spheres& s = w.spheres;
  const double dt = w.dt, h = 0.5 * w.dt;
  const Vec3 g = w.params.gravity;
  // Walls first: their largest move since the wall lists were built enters the spheres' check.
  double wall_move = 0.0;
  for (std::size_t q = 0; q < w.walls.size(); ++q) {
    Wall& wl = w.walls[q];
    const Vec3 d1 = wl.motion.displacement(w.time + dt);
    wl.velocity = (d1 - wl.displacement) / dt;  // exact mean velocity over the step
    wl.displacement = d1;
    wall_move = std::max(wall_move, (d1 - w.wall_disp_at_build[q]).norm());
  }
  const long n = static_cast<long>(s.size());
  const Vec3* __restrict xb = w.x_at_build.data();
  const Vec3* __restrict xw = w.x_at_wall_build.data();
  const double* __restrict allow2 = w.move_allowance2.data();
  const double* __restrict clear = w.wall_clearance.data();
  const bool walls = !w.walls.empty();
  // Largest squared move, and the largest excess over the pair and wall allowances (> 0: stale);
  // maxima do not depend on the order, so neither on the thread count.
  double m2 = 0.0, pair_excess = -1.0, wall_excess = -1.0;
  Vec3* __restrict xs = s.x.data();
  const HalfKick kick(s);
  // Captures by value: captured by reference, every pointer and flag would be reloaded from the
  // stack after each store (the compiler cannot rule out the store hitting the local).
  auto drift = [=](long k, double& mm, double& pe, double& we) {
    kick(k, h, g);
    if (kick.im[k] > 0.0) xs[k] += dt * kick.v[k];
    const double d2 = (xs[k] - xb[k]).squaredNorm();
    mm = std::max(mm, d2);
    pe = std::max(pe, d2 - allow2[k]);
    if (walls) {
      const double slack = clear[k] - wall_move;
      const double dw2 = (xs[k] - xw[k]).squaredNorm();
      we = std::max(we, slack > 0.0 ? dw2 - slack * slack : 1.0);
    }
  };
  if (par(w, s.size())) {
#pragma omp parallel for schedule(static) num_threads(w.params.threads) reduction(max : m2, pair_excess, wall_excess)
    for (long k = 0; k < n; ++k) drift(k, m2, pair_excess, wall_excess);
  } else {
    // parallel_for.hpp: no OpenMP region at all on one thread.
    for (long k = 0; k < n; ++k) drift(k, m2, pair_excess, wall_excess);
  }
  w.max_move = std::sqrt(m2);
  w.pairs_stale = pair_excess > 0.0;
  w.walls_stale = wall_excess > 0.0;
}

void stage_neighbours(World& w) {
  if (w.rebuild_requested) {
    build_neighbours(w);
    return;
  }
  if (w.pairs_stale) build_pair_list(w);
  if (w.walls_stale) build_wall_lists(w);
}

void build_neighbours(World& w) {
  build_pair_list(w);
  build_wall_lists(w);
  w.rebuild_requested = false;
}

namespace {

// Listed pairs above which the contacts stage cuts the spheres in two (PairContacts::split_sphere).
constexpr std::size_t kSplitPairs = 2048;

// The passes of the contacts stage for the list just built; they depend on the list alone, never
// on the thread count.
void set_contact_passes(World& w) {
  PairContacts& p = w.pairs;
  const std::size_t np = p.size();
  p.split_sphere = static_cast<std::uint32_t>(w.spheres.size());
  p.split_pair = np;
  p.split = np > kSplitPairs;
  if (p.split) {
    // the cut at the middle pair's i: about half the pairs on either side (sorted by i)
    p.split_sphere = p.i[np / 2];
    p.split_pair = static_cast<std::size_t>(
        std::lower_bound(p.i.begin(), p.i.end(), p.split_sphere) - p.i.begin());
  }
  const std::size_t ks = p.split_pair;
  p.cross.clear();
  p.cross_chunk.clear();
  if (p.split) {
    p.cross_chunk.push_back(0);
    for (std::size_t k = 0; k < ks; ++k) {
      if (p.j[k] >= p.split_sphere) p.cross.push_back(static_cast<std::uint32_t>(k));
      if ((k + 1) % kChunk == 0 || k + 1 == ks) p.cross_chunk.push_back(static_cast<std::uint32_t>(p.cross.size()));
    }
  }
  const std::size_t chunks = (ks + kChunk - 1) / kChunk + (np - ks + kChunk - 1) / kChunk +
                             (p.split ? (ks + kChunk - 1) / kChunk : 0);
  p.chunk_energy.assign(4 * chunks, 0.0);
}

}  // namespace

void build_pair_list(World& w) {
  const Spheres& s = w.spheres;
  PairContacts& p = w.pairs;
  PairIndexList fresh;
  std::vector<double> clearance;
  find_pairs(s.x, s.radius, w.params.search_radius_factor, w.skin, w.params.threads, fresh,
             &clearance);
  const int threads = par(w, s.size()) ? w.params.threads : 1;
  w.move_allowance2.resize(s.size());
  parallel_for(static_cast<long>(s.size()), threads, [&](long k) {
    const double a = 0.5 * std::max(w.skin, clearance[static_cast<std::size_t>(k)]);
    w.move_allowance2[static_cast<std::size_t>(k)] = a * a;
  });

  // Carry history over: both lists are sorted by (i, j), so each chunk of the new list finds its
  // start in the old one by bisection and merges from there. A pair of the old list keeps its
  // flags (exclude_pair and include_pair keep the listed flags up to date); only a pair new to
  // the list asks the excluded set.
  const std::size_t np = fresh.size();
  std::vector<Vec3> shear(np), damping(np);
  std::vector<std::uint8_t> flags(np);
  const bool any_excluded = !w.excluded_pairs().empty();
  const auto before = [&](std::size_t a, std::uint32_t fi, std::uint32_t fj) {
    return p.i[a] < fi || (p.i[a] == fi && p.j[a] < fj);
  };
  const long chunks = static_cast<long>((np + kChunk - 1) / kChunk);
  parallel_for(chunks, threads, [&](long c) {
    const std::size_t k0 = static_cast<std::size_t>(c) * kChunk, k1 = std::min(np, k0 + kChunk);
    std::size_t a = 0, hi = p.size();
    while (a < hi) {  // first old pair not before the chunk's first new pair
      const std::size_t mid = (a + hi) / 2;
      if (before(mid, fresh.i[k0], fresh.j[k0])) a = mid + 1;
      else hi = mid;
    }
    for (std::size_t k = k0; k < k1; ++k) {
      const std::uint32_t fi = fresh.i[k], fj = fresh.j[k];
      while (a < p.size() && before(a, fi, fj)) ++a;
      if (a < p.size() && p.i[a] == fi && p.j[a] == fj) {
        shear[k] = p.shear[a];
        damping[k] = p.damping[a];
        flags[k] = p.flags[a] & (PairContacts::excluded | PairContacts::touching);
      } else {
        shear[k].setZero();
        damping[k].setZero();
        flags[k] = any_excluded && w.is_excluded(fi, fj) ? PairContacts::excluded : 0;
      }
    }
  });
  p.i = std::move(fresh.i);
  p.j = std::move(fresh.j);
  p.shear = std::move(shear);
  p.damping = std::move(damping);
  p.flags = std::move(flags);
  set_contact_passes(w);
  w.x_at_build = s.x;
  w.max_move = 0.0;
  w.pairs_stale = false;
  ++w.neighbour_builds;
}

void build_wall_lists(World& w) {
  const Spheres& s = w.spheres;
  const std::size_t n = s.size();
  // Wall lists: spheres within the skin of a wall patch, ascending, history carried over; each
  // sphere's clearance to the patches it is not listed for.
  w.wall_contacts.resize(w.walls.size());
  w.wall_disp_at_build.resize(w.walls.size());
  w.wall_clearance.assign(n, std::numeric_limits<double>::infinity());
  for (std::size_t q = 0; q < w.walls.size(); ++q) {
    const Wall& wl = w.walls[q];
    WallContacts& old = w.wall_contacts[q];
    WallContacts nw;
    const int patches = wall_patch_count(wl);
    std::size_t a = 0;
    for (std::size_t k = 0; k < n; ++k) {
      for (int pt = 0; pt < patches; ++pt) {
        const WallProximity pr = wall_proximity(wl, pt, s.x[k]);
        const double gap = pr.gap - s.radius[k];
        if (!(gap < w.skin)) {
          w.wall_clearance[k] = std::min(w.wall_clearance[k], gap);
          continue;
        }
        nw.sphere.push_back(static_cast<std::uint32_t>(k));
        nw.patch.push_back(static_cast<std::uint8_t>(pt));
        while (a < old.sphere.size() &&
               (old.sphere[a] < k || (old.sphere[a] == k && old.patch[a] < pt)))
          ++a;
        const bool same = a < old.sphere.size() && old.sphere[a] == k && old.patch[a] == pt;
        nw.shear.push_back(same ? old.shear[a] : Vec3::Zero());
        nw.damping.push_back(same ? old.damping[a] : Vec3::Zero());
        nw.touching.push_back(same ? old.touching[a] : 0);
      }
    }
    const std::size_t m = nw.sphere.size();
    nw.force.assign(m, Vec3::Zero());
    nw.torque.assign(m, Vec3::Zero());
    nw.energy.assign(m, Eigen::Vector3d::Zero());
    old = std::move(nw);
    w.wall_disp_at_build[q] = wl.displacement;
  }
  w.x_at_wall_build = s.x;
  w.walls_stale = false;
  ++w.wall_builds;
}

void stage_contacts(World& w) {
  Spheres& s = w.spheres;
  PairContacts& p = w.pairs;
  const PairConstants* const table = w.materials.pair_table().data();
  const std::size_t nm = w.materials.size();
  const double dt = w.dt;
  // Raw pointers: the compiler then knows the outputs do not alias the sphere state.
  const Vec3* __restrict x = s.x.data();
  const Vec3* __restrict v = s.v.data();
  const Vec3* __restrict om = s.w.data();
  const double* __restrict radius = s.radius.data();
  const std::uint32_t* __restrict pi = p.i.data();
  const std::uint32_t* __restrict pj = p.j.data();
  std::uint8_t* __restrict flags = p.flags.data();
  Vec3* __restrict shear = p.shear.data();
  Vec3* __restrict damping = p.damping.data();

  // The pairs add their loads straight to the spheres (pair_kernel.hpp), in the passes of
  // set_contact_passes: every sphere receives its contributions in the same order whatever the
  // thread count, so the sums are bit-identical.
  std::fill(s.f.begin(), s.f.end(), Vec3::Zero());
  std::fill(s.t.begin(), s.t.end(), Vec3::Zero());
  PairKernelArgs args{x, v, om, radius, pi, pj, s.inv_mass.data(), s.material.data(), nm, table,
                      flags, shear, damping, dt, false, s.f.data(), s.t.data()};
  args.spheres = static_cast<std::uint32_t>(s.size());
  for (const PairConstants& pc : w.materials.pair_table()) args.rolling = args.rolling || pc.rolling > 0.0;
  const std::size_t np = p.size(), ks = p.split_pair;
  const std::uint32_t cut = p.split_sphere, all = std::numeric_limits<std::uint32_t>::max();
  const bool split = p.split;
  const std::size_t chunks_a = (ks + kChunk - 1) / kChunk, chunks_b = (np - ks + kChunk - 1) / kChunk;
  // Pairs [begin, end) with j in [jb, je), chunk by chunk, the sums into chunk_energy from chunk0.
  const auto pass = [&](std::size_t begin, std::size_t end, std::uint32_t jb, std::uint32_t je,
                        std::size_t chunk0) {
    PairKernelArgs a = args;
    a.j_begin = jb;
    a.j_end = je;
    for (std::size_t c = 0; begin + c * kChunk < end; ++c) {
      const std::size_t b0 = begin + c * kChunk, e0 = std::min(end, b0 + kChunk);
      const std::array<double, 4> e = pair_forces(a, static_cast<long>(b0), static_cast<long>(e0));
      std::copy(e.begin(), e.end(), p.chunk_energy.begin() + static_cast<long>(4 * (chunk0 + c)));
    }
  };
  if (split && w.params.threads > 1) {
    // A and B touch disjoint spheres: one thread each.
    parallel_for(2, 2, [&](long q) {
      if (q == 0) pass(0, ks, 0, cut, 0);
      else pass(ks, np, 0, all, chunks_a);
    });
  } else {
    pass(0, ks, 0, split ? cut : all, 0);
    pass(ks, np, 0, all, chunks_a);
  }
  if (split) {
    // C: the pairs across the cut, visited alone, chunk by chunk of pass A's range
    PairKernelArgs a = args;
    a.j_begin = cut;
    a.j_end = all;
    a.index = p.cross.data();
    for (std::size_t c = 0; c < chunks_a; ++c) {
      std::array<double, 4> e{};
      if (p.cross_chunk[c + 1] > p.cross_chunk[c])
        e = pair_forces(a, static_cast<long>(p.cross_chunk[c]), static_cast<long>(p.cross_chunk[c + 1]));
      std::copy(e.begin(), e.end(), p.chunk_energy.begin() + static_cast<long>(4 * (chunks_a + chunks_b + c)));
    }
  }

  // Sphere-wall contacts (walls have infinite mass and radius), wall by wall, in batches
  // (wall_kernel.hpp); each entry writes its own slots, then the loads reach the spheres in list
  // order.
  for (std::size_t wq = 0; wq < w.walls.size(); ++wq) {
    WallContacts& c = w.wall_contacts[wq];
    const long m = static_cast<long>(c.sphere.size());
    const WallKernelArgs wa{&w.walls[wq], x, v, om, radius, s.mass.data(), s.inv_mass.data(),
                            s.material.data(), table, nm, dt};
    constexpr long kWallBlock = 256;  // entries a task: any split gives the same slots
    const long blocks = (m + kWallBlock - 1) / kWallBlock;
    parallel_for(blocks, par(w, c.sphere.size()) ? w.params.threads : 1, [&](long q) {
      wall_forces(wa, c, q * kWallBlock, std::min(m, (q + 1) * kWallBlock));
    });
    for (long e = 0; e < m; ++e) {
      if (!c.touching[e]) continue;
      s.f[c.sphere[e]] += c.force[e];
      s.t[c.sphere[e]] += c.torque[e];
    }
  }
}

void stage_walls(World& w) {
  const Spheres& s = w.spheres;
  for (std::size_t q = 0; q < w.walls.size(); ++q) {
    Wall& wl = w.walls[q];
    const WallContacts& c = w.wall_contacts[q];
    const Vec3 o = wl.origin + wl.displacement;
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    for (std::size_t e = 0; e < c.sphere.size(); ++e) {
      if (!c.touching[e]) continue;
      const Vec3& fs = c.force[e];
      f -= fs;
      t -= (s.x[c.sphere[e]] - o).cross(fs) + c.torque[e];
    }
    // Work of the wall on the spheres over this step, trapezoidal in the force.
    const Vec3 step_disp = wl.velocity * w.dt;
    wl.work -= 0.5 * (wl.force + f).dot(step_disp);
    wl.force = f;
    wl.torque = t;
  }
}

void stage_integrate(World& w) {
  Spheres& s = w.spheres;
  const double h = 0.5 * w.dt;
  const Vec3 g = w.params.gravity;
  const double vmax = w.params.max_speed, wmax = w.params.max_angular_speed;
  const long n = static_cast<long>(s.size());
  const HalfKick kick(s);
  parallel_for(n, par(w, s.size()) ? w.params.threads : 1, [=](long k) { kick(k, h, g); });
  if (vmax > 0.0 || wmax > 0.0) {
    // thesis section 6: speed caps against 'splattering'; the energy removed is booked.
    const auto removed = chunked_sum<1>(s.size(), w.params.threads, w.scratch,
                                        [&](std::size_t k, std::array<double, 1>& acc) {
      if (vmax > 0.0) {
        const double v2 = s.v[k].squaredNorm();
        if (v2 > vmax * vmax) {
          acc[0] += 0.5 * s.mass[k] * (v2 - vmax * vmax);
          s.v[k] *= vmax / std::sqrt(v2);
        }
      }
      if (wmax > 0.0) {
        const double w2 = s.w[k].squaredNorm();
        if (w2 > wmax * wmax) {
          acc[0] += 0.5 * s.inertia[k] * (w2 - wmax * wmax);
          s.w[k] *= wmax / std::sqrt(w2);
        }
      }
    });
    w.energy.cap_loss += removed[0];
  }
  w.time += w.dt;
  ++w.step_count;
}

void stage_record(World& w) {
  const Spheres& s = w.spheres;
  const Vec3 g = w.params.gravity;
  const double vlim2 = w.blowup_speed * w.blowup_speed;
  const auto ke = chunked_sum<4>(s.size(), w.params.threads, w.scratch,
                                 [&](std::size_t k, std::array<double, 4>& acc) {
    const double v2 = s.v[k].squaredNorm();
    acc[0] += 0.5 * s.mass[k] * v2;
    acc[1] += 0.5 * s.inertia[k] * s.w[k].squaredNorm();
    if (s.inv_mass[k] > 0.0) acc[2] -= s.mass[k] * g.dot(s.x[k]);
    // A NaN fails every comparison: flag it as well as an absurd speed.
    if (!(v2 <= vlim2) || !std::isfinite(s.x[k].squaredNorm()) || !std::isfinite(s.w[k].squaredNorm()))
      acc[3] += 1.0;
  });
  w.energy.kinetic = ke[0];
  w.energy.rotational = ke[1];
  w.energy.gravity_potential = ke[2];

  const PairContacts& p = w.pairs;
  double elastic = 0.0, damp = 0.0, fric = 0.0;
  std::size_t contacts = 0;
  for (std::size_t c = 0; c + 3 < p.chunk_energy.size(); c += 4) {
    elastic += p.chunk_energy[c];
    damp += p.chunk_energy[c + 1];
    fric += p.chunk_energy[c + 2];
    contacts += static_cast<std::size_t>(p.chunk_energy[c + 3]);
  }
  double wall_work = 0.0;
  for (std::size_t q = 0; q < w.walls.size(); ++q) {
    const WallContacts& c = w.wall_contacts[q];
    for (std::size_t e = 0; e < c.sphere.size(); ++e) {
      if (!c.touching[e]) continue;
      elastic += c.energy[e][0];
      damp += c.energy[e][1];
      fric += c.energy[e][2];
      ++contacts;
    }
    wall_work += w.walls[q].work;
  }
  w.energy.elastic = elastic;
  w.energy.damping_loss += damp;
  w.energy.friction_loss += fric;
  w.energy.wall_work = wall_work;
  w.contact_count = contacts;

  if (ke[3] > 0.0) {
    // Name the first offending sphere (lowest index: deterministic).
    long bad = -1;
    for (std::size_t k = 0; k < s.size(); ++k) {
      const double v2 = s.v[k].squaredNorm();
      if (!(v2 <= vlim2) || !std::isfinite(s.x[k].squaredNorm()) || !std::isfinite(s.w[k].squaredNorm())) {
        bad = static_cast<long>(k);
        break;
      }
    }
    const double speed = s.v[bad].norm();
    const double dt_c = w.critical_time_step();
    const char* cause;
    if (w.step_count <= 20) cause = "spheres overlapping too much at the start (check the initial packing and wall positions)";
    else if (w.dt > 0.5 * dt_c) cause = "the time step is too large for the stiffest contact or bond; reduce it";
    else cause = "a sphere squeezed far into another or a wall (a wall moving too fast, or too large a time step)";
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "simulation blew up at step %llu (t = %.6g s): sphere %lu (id %llu) has %s "
                  "(speed %.4g m/s, limit %.4g m/s; dt = %.4g s = %.3g x critical); likely cause: %s",
                  static_cast<unsigned long long>(w.step_count), w.time,
                  static_cast<unsigned long>(bad), static_cast<unsigned long long>(s.id[bad]),
                  std::isfinite(speed) ? "an absurd speed" : "a non-finite state", speed,
                  w.blowup_speed, w.dt, w.dt / dt_c, cause);
    w.status = {false, w.step_count, bad, buf};
  }
}

}  // namespace bpmcal::engine
