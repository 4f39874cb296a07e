#pragma once
// hertz_mindlin.hpp's law for one lane of a batch, branch-free: the scalar law's operations in
// its order, its branches turned into selects, so that the batch loops of pair_kernel.cpp and
// wall_kernel.cpp vectorise and still give the scalar law's bits. The caller forms the contact
// geometry (normal, overlap, R*, m*) and the relative velocity at the contact point, and the
// torques from the tangential force; rolling resistance stays scalar (in the callers).
#include <cmath>

#include "engine/material.hpp"

namespace bpmcal::engine {

// Lane q's material-pair constants, the inputs of hertz_mindlin_lane below besides the geometry.
template <class Batch>
[[gnu::always_inline]] inline void stage_pair_constants(Batch& b, int q, const PairConstants& pc) {
  b.es[q] = pc.e_star;
  b.gs[q] = pc.g_star;
  b.cnf[q] = pc.damping_n;
  b.ctf[q] = pc.damping_t;
  b.mu[q] = pc.friction;
  b.nt[q] = pc.no_tension ? 1.0 : 0.0;
}

// The tangential force on body i (N): the callers form the torques from it.
struct Tangential {
  double x, y, z;
};

// Lane q of batch b (pair_kernel.cpp's and wall_kernel.cpp's batches: arrays of B doubles named
// as below). In: n, the unit normal from j to i; dn > 0, the overlap (m); r_star (m), m_star
// (kg); vr, the velocity of i relative to j at the contact point (m/s); dt (s); and from the
// batch es, gs (E*, G*, Pa), cnf, ctf (PairConstants' damping_n, damping_t), mu (mu_s), nt
// (non-zero: clamp the normal force at 0), sx.. (the tangential spring, m) and pdx.. (last
// step's damping force on i, N). Out, into the batch: sx.. and pdx.. replaced; fx.. the force on
// i (N), fnv the normal force (N), eel the stored elastic energy (J), edm the damping loss
// (J, trapezoidal as the scalar law), efr the Coulomb slip loss (J).
template <class Batch>
[[gnu::always_inline]] inline Tangential hertz_mindlin_lane(Batch& b, int q, double nx, double ny, double nz,
                                                            double dn, double r_star, double m_star, double vrx,
                                                            double vry, double vrz, double dt) {
  const double es = b.es[q], gs = b.gs[q], cnf = b.cnf[q], ctf = b.ctf[q], mu = b.mu[q];
  const bool no_tension = b.nt[q] != 0.0;
  double sx = b.sx[q], sy = b.sy[q], sz = b.sz[q];
  const double pdx = b.pdx[q], pdy = b.pdy[q], pdz = b.pdz[q];
  const double sq = std::sqrt(r_star * dn);
  const double sn = 2.0 * es * sq;  // thesis Eq. 8
  const double st = 8.0 * gs * sq;  // thesis Eq. 11
  const double vn = vrx * nx + vry * ny + vrz * nz;
  const double vtx = vrx - vn * nx, vty = vry - vn * ny, vtz = vrz - vn * nz;
  const double fn_el = (2.0 / 3.0) * sn * dn;  // Eq. 2
  const double root = std::sqrt(m_star * sq);
  const double cn = cnf * root;
  const double fn0 = fn_el - cn * vn;  // Eq. 3
  // A non-adhesive contact does not pull: the damping then only cancels the elastic force.
  const bool pull = no_tension && fn0 < 0.0;
  const double fn = pull ? 0.0 : fn0;
  double fdx = pull ? (-fn_el) * nx : (-cn * vn) * nx;
  double fdy = pull ? (-fn_el) * ny : (-cn * vn) * ny;
  double fdz = pull ? (-fn_el) * nz : (-cn * vn) * nz;

  // Rotate the spring into the tangent plane, keeping its length, then advance it.
  const double s2 = sx * sx + sy * sy + sz * sz;
  const double sdn = sx * nx + sy * ny + sz * nz;
  const double rx = sx - sdn * nx, ry = sy - sdn * ny, rz = sz - sdn * nz;
  const double r2 = rx * rx + ry * ry + rz * rz;
  const double scale = std::sqrt(s2 / (r2 > 0.0 ? r2 : 1.0));
  sx = s2 > 0.0 ? (r2 > 0.0 ? rx * scale : rx) : sx;
  sy = s2 > 0.0 ? (r2 > 0.0 ? ry * scale : ry) : sy;
  sz = s2 > 0.0 ? (r2 > 0.0 ? rz * scale : rz) : sz;
  sx += vtx * dt;
  sy += vty * dt;
  sz += vtz * dt;

  const double ct = ctf * root;
  const double cap = mu * (fn > 0.0 ? fn : 0.0);
  const double fsx = -st * sx, fsy = -st * sy, fsz = -st * sz;  // Eq. 9, the spring
  const double fs2 = fsx * fsx + fsy * fsy + fsz * fsz;
  const bool sliding = fs2 > cap * cap;
  // Sliding: the spring slips back to hold mu F_n.
  const double fsn = std::sqrt(fs2);
  const double keep = cap / (sliding ? fsn : 1.0);
  const double loss_slide = cap * (1.0 - keep) * fsn / st;
  // Sticking: spring + damping (Eq. 10), the sum capped.
  double tx = fsx - ct * vtx, ty = fsy - ct * vty, tz = fsz - ct * vtz;
  const double t2 = tx * tx + ty * ty + tz * tz;
  const double tscale = t2 > cap * cap ? cap / std::sqrt(t2 > 0.0 ? t2 : 1.0) : 1.0;
  tx *= tscale;  // (x 1.0 when not capped: exact)
  ty *= tscale;
  tz *= tscale;
  const double ftx = sliding ? fsx * keep : tx;
  const double fty = sliding ? fsy * keep : ty;
  const double ftz = sliding ? fsz * keep : tz;
  sx = sliding ? sx * keep : sx;
  sy = sliding ? sy * keep : sy;
  sz = sliding ? sz * keep : sz;
  fdx = sliding ? fdx : fdx + (tx - fsx);
  fdy = sliding ? fdy : fdy + (ty - fsy);
  fdz = sliding ? fdz : fdz + (tz - fsz);
  b.efr[q] = sliding ? loss_slide : 0.0;
  b.edm[q] = -0.5 * dt * ((fdx + pdx) * vrx + (fdy + pdy) * vry + (fdz + pdz) * vrz);
  b.pdx[q] = fdx;
  b.pdy[q] = fdy;
  b.pdz[q] = fdz;
  b.sx[q] = sx;
  b.sy[q] = sy;
  b.sz[q] = sz;
  b.fnv[q] = fn;
  b.fx[q] = fn * nx + ftx;
  b.fy[q] = fn * ny + fty;
  b.fz[q] = fn * nz + ftz;
  b.eel[q] = 0.4 * fn_el * dn + 0.5 * st * (sx * sx + sy * sy + sz * sz);
  return {ftx, fty, ftz};
}

}  // namespace bpmcal::engine
