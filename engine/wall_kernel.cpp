#include "engine/wall_kernel.hpp"

#include <cmath>

#include "engine/hertz_mindlin_lane.hpp"
#include "engine/contact_lists.hpp"

namespace bpmcal::engine {

namespace {

constexpr int B = 64;  // batch of touching entries staged at once

struct WallBatch {
  // Inputs.
  alignas(64) double nx[B], ny[B], nz[B], dn[B], l[B], r[B], m[B];
  alignas(64) double vrx[B], vry[B], vrz[B], sx[B], sy[B], sz[B], pdx[B], pdy[B], pdz[B];
  alignas(64) double es[B], gs[B], cnf[B], ctf[B], mu[B], nt[B];
  // Outputs (sx.. and pdx.. are updated in place).
  alignas(64) double fx[B], fy[B], fz[B], tx[B], ty[B], tz[B], fnv[B], eel[B], edm[B], efr[B];
  long idx[B];
};

// hertz_mindlin() with has_j false, R* = r, m* = m, over m staged entries, branch-free (the
// rolling torque is added by the caller).
__attribute__((target_clones("avx512f", "avx2", "default")))
void batch_wall_law(WallBatch& b, int m, double dt) {
  for (int q = 0; q < m; ++q) {
    const double nx = b.nx[q], ny = b.ny[q], nz = b.nz[q], dn = b.dn[q];
    const double vrx = b.vrx[q], vry = b.vry[q], vrz = b.vrz[q];
    // The wall is body j with infinite mass and radius: R* = r, m* = m.
    const Tangential ft = hertz_mindlin_lane(b, q, nx, ny, nz, dn, b.r[q], b.m[q], vrx, vry, vrz, dt);
    const double ftx = ft.x, fty = ft.y, ftz = ft.z;
    const double nfx = ny * ftz - nz * fty, nfy = nz * ftx - nx * ftz, nfz = nx * fty - ny * ftx;
    const double l = b.l[q];
    b.tx[q] = -l * nfx;
    b.ty[q] = -l * nfy;
    b.tz[q] = -l * nfz;
  }
}

}  // namespace

void wall_forces(const WallKernelArgs& a, WallContacts& c, long begin, long end) {
  const Wall& wl = *a.wall;
  const PairConstants* table = a.table;
  const double dt = a.dt;
  WallBatch b;
  int m = 0;

  auto flush = [&] {
    batch_wall_law(b, m, dt);
    for (int q = 0; q < m; ++q) {
      const long e = b.idx[q];
      const std::uint32_t k = c.sphere[static_cast<std::size_t>(e)];
      Vec3 torque(b.tx[q], b.ty[q], b.tz[q]);
      double loss_fric = b.efr[q];
      const PairConstants& pc = table[a.material[k] * a.materials + wl.material];
      const double fn = b.fnv[q];
      if (pc.rolling > 0.0 && fn > 0.0) {
        // Rolling resistance (hertz_mindlin.hpp) against the sphere's own spin.
        const double wi2 = a.w[k].squaredNorm();
        if (wi2 > 0.0) {
          const double wn = std::sqrt(wi2);
          torque -= (pc.rolling * fn * b.l[q] / wn) * a.w[k];
          loss_fric += pc.rolling * fn * b.l[q] * wn * dt;
        }
      }
      const auto s = static_cast<std::size_t>(e);
      c.force[s] = Vec3(b.fx[q], b.fy[q], b.fz[q]);
      c.torque[s] = torque;
      c.energy[s] = Eigen::Vector3d(b.eel[q], b.edm[q], loss_fric);
      c.shear[s] = Vec3(b.sx[q], b.sy[q], b.sz[q]);
      c.damping[s] = Vec3(b.pdx[q], b.pdy[q], b.pdz[q]);
    }
    m = 0;
  };

  for (long e = begin; e < end; ++e) {
    const auto s = static_cast<std::size_t>(e);
    const std::uint32_t k = c.sphere[s];
    const WallProximity pr = wall_proximity(wl, c.patch[s], a.x[k]);
    const double r = a.radius[k];
    if (!(pr.gap < r) || a.inv_mass[k] == 0.0) {
      c.touching[s] = 0;
      c.shear[s].setZero();
      c.damping[s].setZero();
      continue;
    }
    c.touching[s] = 1;
    const double dn = r - pr.gap;
    const PairConstants& pc = table[a.material[k] * a.materials + wl.material];
    // The lever arm: to the middle of the overlap (lever 0.5) or the radius (lever 0, Chung &
    // Ooi 2011's rigid-body arm); 0.5 * dn is the same rounding as the constant it replaced.
    const double l = r - pc.lever * dn;
    // (as one Eigen expression, the same operations as the scalar law's callers)
    const Vec3 vrel = a.v[k] - l * a.w[k].cross(pr.n) - wl.velocity;
    b.idx[m] = e;
    b.nx[m] = pr.n.x();
    b.ny[m] = pr.n.y();
    b.nz[m] = pr.n.z();
    b.dn[m] = dn;
    b.l[m] = l;
    b.r[m] = r;
    b.m[m] = a.mass[k];
    b.vrx[m] = vrel.x();
    b.vry[m] = vrel.y();
    b.vrz[m] = vrel.z();
    b.sx[m] = c.shear[s].x();
    b.sy[m] = c.shear[s].y();
    b.sz[m] = c.shear[s].z();
    b.pdx[m] = c.damping[s].x();
    b.pdy[m] = c.damping[s].y();
    b.pdz[m] = c.damping[s].z();
    stage_pair_constants(b, m, pc);
    if (++m == B) flush();
  }
  if (m > 0) flush();
}

}  // namespace bpmcal::engine
