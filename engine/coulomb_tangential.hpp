#pragma once
// The tangential part of hertz_mindlin.hpp's law (thesis Eq. 9-10 with the Coulomb cap),
// branch-free, for the batch kernels (pair_kernel.cpp, wall_kernel.cpp): the scalar law's
// operations in its order, its branches turned into selects so that the batch loops vectorise.
#include <cmath>

namespace bpmcal::engine {

// st, ct: tangential stiffness (N/m) and damping coefficient (N s/m); cap = mu_s max(F_n, 0)
// (N); vt: tangential relative velocity at the contact (m/s); s: the spring (m), already turned
// into the tangent plane and advanced by vt dt, shortened here when it slips. Writes the
// tangential force on body i (N) to ft, adds the tangential damping force to fd (N), and
// returns the energy the slip dissipated this step (J).
[[gnu::always_inline]] inline double coulomb_tangential(double st, double ct, double cap, double vtx,
                                                        double vty, double vtz, double& sx, double& sy,
                                                        double& sz, double& ftx, double& fty, double& ftz,
                                                        double& fdx, double& fdy, double& fdz) {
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
  ftx = sliding ? fsx * keep : tx;
  fty = sliding ? fsy * keep : ty;
  ftz = sliding ? fsz * keep : tz;
  sx = sliding ? sx * keep : sx;
  sy = sliding ? sy * keep : sy;
  sz = sliding ? sz * keep : sz;
  fdx = sliding ? fdx : fdx + (tx - fsx);
  fdy = sliding ? fdy : fdy + (ty - fsy);
  fdz = sliding ? fdz : fdz + (tz - fsz);
  return sliding ? loss_slide : 0.0;
}

}  // namespace bpmcal::engine
