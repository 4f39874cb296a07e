#include "engine/pair_kernel.hpp"

#include <algorithm>
#include <cmath>

#include "engine/hertz_mindlin_lane.hpp"
#include "engine/contact_lists.hpp"

namespace bpmcal::engine {

namespace {

constexpr int B = 64;  // batch of touching pairs staged at once
constexpr std::uint32_t kAhead = 2048;  // look-ahead of the position prefetch (spheres)

// One pair's loads: force on i (j gets its opposite), torques about the two centres.
struct PairLoad {
  Vec3 force;     // (N)
  Vec3 torque_i;  // (N m)
  Vec3 torque_j;  // (N m)
};

struct Batch {
  // Inputs.
  alignas(64) double dx[B], dy[B], dz[B], d2[B], rsum[B], ra[B], rb[B], ima[B], imb[B];
  alignas(64) double dvx[B], dvy[B], dvz[B], wax[B], way[B], waz[B], wbx[B], wby[B], wbz[B];
  alignas(64) double sx[B], sy[B], sz[B], pdx[B], pdy[B], pdz[B];
  alignas(64) double es[B], gs[B], cnf[B], ctf[B], mu[B], nt[B], lv[B];
  // Outputs.
  alignas(64) double fx[B], fy[B], fz[B], tix[B], tiy[B], tiz[B], tjx[B], tjy[B], tjz[B];
  alignas(64) double fnv[B], lia[B], ljb[B], eel[B], edm[B], efr[B];
  long idx[B];
};

// The Hertz–Mindlin law of hertz_mindlin.hpp over m staged pairs, branch-free.
__attribute__((target_clones("avx512f", "avx2", "default")))
void batch_law(Batch& b, int m, double dt) {
  for (int q = 0; q < m; ++q) {
    const double dist = std::sqrt(b.d2[q]);
    const double inv = 1.0 / dist;
    const double nx = b.dx[q] * inv, ny = b.dy[q] * inv, nz = b.dz[q] * inv;
    const double dn = b.rsum[q] - dist;
    // Equivalent radius and mass (thesis Eq. 5-6) from the spheres' own radii and inverse
    // masses, in the same operations the pair list once stored them with: no per-pair record
    // to stream from memory, and the divisions run vectorised here.
    const double rstar = b.ra[q] * b.rb[q] / b.rsum[q];
    const double mstar = 1.0 / (b.ima[q] + b.imb[q]);
    // Lever arms: to the middle of the overlap (lv = 0.5) or the radius (lv = 0, Chung & Ooi
    // 2011's rigid-body arm); 0.5 * dn is the same rounding as the constant it replaced.
    const double li = b.ra[q] - b.lv[q] * dn, lj = b.rb[q] - b.lv[q] * dn;
    // v_rel = (v_a - v_b) - (li w_a + lj w_b) x n
    const double cx = li * b.wax[q] + lj * b.wbx[q];
    const double cy = li * b.way[q] + lj * b.wby[q];
    const double cz = li * b.waz[q] + lj * b.wbz[q];
    const double vrx = b.dvx[q] - (cy * nz - cz * ny);
    const double vry = b.dvy[q] - (cz * nx - cx * nz);
    const double vrz = b.dvz[q] - (cx * ny - cy * nx);

    const Tangential ft = hertz_mindlin_lane(b, q, nx, ny, nz, dn, rstar, mstar, vrx, vry, vrz, dt);
    const double ftx = ft.x, fty = ft.y, ftz = ft.z;
    const double nfx = ny * ftz - nz * fty, nfy = nz * ftx - nx * ftz, nfz = nx * fty - ny * ftx;
    b.tix[q] = -li * nfx;
    b.tiy[q] = -li * nfy;
    b.tiz[q] = -li * nfz;
    b.tjx[q] = -lj * nfx;
    b.tjy[q] = -lj * nfy;
    b.tjz[q] = -lj * nfz;
    b.lia[q] = li;
    b.ljb[q] = lj;
  }
}

// Stages the inputs of touching pair k (spheres i, j) at slot q of the batch. Inlined into the
// gather loop, so its loads and stores stay those of the loop written out in place.
[[gnu::always_inline]] inline void gather_pair(Batch& b, int q, long k, std::uint32_t i, std::uint32_t j,
                                               const PairConstants& pc, const double* __restrict radius,
                                               const double* __restrict inv_mass, const Vec3* __restrict v,
                                               const Vec3* __restrict w, const Vec3* __restrict shear,
                                               const Vec3* __restrict damping) {
  b.ra[q] = radius[i];
  b.rb[q] = radius[j];
  b.ima[q] = inv_mass[i];
  b.imb[q] = inv_mass[j];
  const Vec3 dv = v[i] - v[j];
  b.dvx[q] = dv.x();
  b.dvy[q] = dv.y();
  b.dvz[q] = dv.z();
  b.wax[q] = w[i].x();
  b.way[q] = w[i].y();
  b.waz[q] = w[i].z();
  b.wbx[q] = w[j].x();
  b.wby[q] = w[j].y();
  b.wbz[q] = w[j].z();
  b.sx[q] = shear[k].x();
  b.sy[q] = shear[k].y();
  b.sz[q] = shear[k].z();
  b.pdx[q] = damping[k].x();
  b.pdy[q] = damping[k].y();
  b.pdz[q] = damping[k].z();
  stage_pair_constants(b, q, pc);
  b.lv[q] = pc.lever;
}

// Rolling resistance (hertz_mindlin.hpp) of a touching pair with rolling friction coefficient
// `rolling` > 0 and normal force fn > 0 (N): a torque against each sphere's spin wi, wj (rad/s)
// with lever arms li, lj (m), and its dissipated energy over the step added to loss_fric (J),
// i's term first. Rare enough to stay scalar.
[[gnu::always_inline]] inline void rolling_resistance(double rolling, double fn, double li, double lj,
                                                      const Vec3& wi, const Vec3& wj, double dt, PairLoad& l,
                                                      double& loss_fric) {
  const double wi2 = wi.squaredNorm();
  if (wi2 > 0.0) {
    const double wn = std::sqrt(wi2);
    l.torque_i -= (rolling * fn * li / wn) * wi;
    loss_fric += rolling * fn * li * wn * dt;
  }
  const double wj2 = wj.squaredNorm();
  if (wj2 > 0.0) {
    const double wn = std::sqrt(wj2);
    l.torque_j -= (rolling * fn * lj / wn) * wj;
    loss_fric += rolling * fn * lj * wn * dt;
  }
}

}  // namespace

std::array<double, 4> pair_forces(const PairKernelArgs& a, long begin, long end) {
  // Local copies of the pointers: read through `a` (memory the stores below might reach, as far
  // as the compiler can tell -- the flag stores are bytes, which alias anything), every one of
  // them would be reloaded after each store. The lambda below captures them by value for the
  // same reason.
  const double* __restrict inv_mass = a.inv_mass;
  const std::uint32_t* __restrict material = a.material;
  const std::size_t nm = a.materials;
  const Vec3* __restrict x = a.x;
  const Vec3* __restrict v = a.v;
  const Vec3* __restrict w = a.w;
  const double* __restrict radius = a.radius;
  const std::uint32_t* __restrict pi = a.pi;
  const std::uint32_t* __restrict pj = a.pj;
  const PairConstants* __restrict table = a.table;
  std::uint8_t* __restrict flags = a.flags;
  Vec3* __restrict shear = a.shear;
  Vec3* __restrict damping = a.damping;
  Vec3* __restrict fo = a.f;
  Vec3* __restrict to = a.t;
  const double dt = a.dt;
  const bool rolling = a.rolling;
  const std::uint32_t j_begin = a.j_begin, j_end = a.j_end;
  const std::uint32_t* __restrict index = a.index;
  std::array<double, 4> sum{};
  Batch b;
  int m = 0;
  const std::uint32_t last = a.spheres > 0 ? a.spheres - 1 : 0;  // 0: no look-ahead

  // Two passes per batch. The filter (below) visits every listed pair and appends each touching
  // one to the batch without a branch on the outcome: a branch there mispredicts on about one
  // pair in six in a settling bed, and each miss throws away the loads of the pairs after it,
  // so the random reads of x[j] were paid one after another. The gather (here) then reads the
  // rest of the touching pairs' inputs with no unpredictable branch at all.
  auto flush = [&b, &m, &sum, inv_mass, material, nm, v, w, radius, pi, pj, table, shear, damping, fo, to, dt,
                rolling] {
    for (int q = 0; q < m; ++q) {
      const long k = b.idx[q];
      const std::uint32_t i = pi[k], j = pj[k];
      gather_pair(b, q, k, i, j, table[material[i] * nm + material[j]], radius, inv_mass, v, w, shear, damping);
    }
    batch_law(b, m, dt);
    for (int q = 0; q < m; ++q) {
      const long k = b.idx[q];
      const std::uint32_t i = pi[k], j = pj[k];
      PairLoad l{Vec3(b.fx[q], b.fy[q], b.fz[q]), Vec3(b.tix[q], b.tiy[q], b.tiz[q]),
                           Vec3(b.tjx[q], b.tjy[q], b.tjz[q])};
      double loss_fric = b.efr[q];
      if (rolling) {
        const PairConstants& pc = table[material[i] * nm + material[j]];
        const double fn = b.fnv[q];
        if (pc.rolling > 0.0 && fn > 0.0) rolling_resistance(pc.rolling, fn, b.lia[q], b.ljb[q], w[i], w[j], dt, l, loss_fric);
      }
      fo[i] += l.force;
      to[i] += l.torque_i;
      fo[j] -= l.force;
      to[j] += l.torque_j;
      shear[k] = Vec3(b.sx[q], b.sy[q], b.sz[q]);
      damping[k] = Vec3(b.pdx[q], b.pdy[q], b.pdz[q]);
      sum[0] += b.eel[q];
      sum[1] += b.edm[q];
      sum[2] += loss_fric;
      sum[3] += 1.0;
    }
    m = 0;
  };

  for (long q = begin; q < end; ++q) {
    const long k = index ? static_cast<long>(index[q]) : q;
    const std::uint8_t fl = flags[k];
    if (fl & PairContacts::excluded) {
      // (a bonded pair that touched when its bond formed loses the flag; the store only then,
      // so the bed's many bonded pairs leave their cache lines clean)
      if (fl != PairContacts::excluded) flags[k] = PairContacts::excluded;
      continue;
    }
    const std::uint32_t j = pj[k];
    if (j < j_begin || j >= j_end) continue;  // another pass's pair
    const std::uint32_t i = pi[k];
    // The partners j of the pairs ahead lie up to a few thousand spheres beyond i (Morton
    // order): the first read of their lines misses every cache once the state outgrows it, and
    // the hardware prefetcher cannot foresee those reads. Fetching the position and radius
    // lines kAhead spheres ahead of i (a plain sequential stream) has them in cache when the
    // first pair reaches them (4-6 % faster at 100k spheres; the other arrays gained nothing).
    if (last > 0) {
      const std::uint32_t ia = std::min(i + kAhead, last);
      __builtin_prefetch(&x[ia]);
      __builtin_prefetch(&radius[ia]);
    }
    const double rs = radius[i] + radius[j];
    const Vec3 d = x[i] - x[j];
    const double d2 = d.squaredNorm();
    const bool touch = !(d2 >= rs * rs || d2 == 0.0);
    flags[k] = touch ? PairContacts::touching : std::uint8_t{0};
    if (fl && !touch) {  // the contact just ended (rare: predicted)
      shear[k].setZero();
      damping[k].setZero();
    }
    // The gather and the scatter will read j's velocities and loads: start those misses now,
    // while the filter goes on (i's lie in order and stream in by themselves).
    __builtin_prefetch(&v[j]);
    __builtin_prefetch(&w[j]);
    __builtin_prefetch(&radius[j]);
    __builtin_prefetch(&fo[j], 1);
    __builtin_prefetch(&to[j], 1);
    // Written whatever the outcome; only a touching pair moves m on.
    b.idx[m] = k;
    b.dx[m] = d.x();
    b.dy[m] = d.y();
    b.dz[m] = d.z();
    b.d2[m] = d2;
    b.rsum[m] = rs;
    m += touch ? 1 : 0;
    if (m == B) flush();
  }
  if (m > 0) flush();
  return sum;
}

}  // namespace bpmcal::engine
