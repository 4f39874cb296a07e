#pragma once
// Hertz–Mindlin (no slip) contact law, exactly as thesis section 2.2.3, Eq. 2-11 (the
// formulation EDEM documents), for one contact given its geometry and relative motion:
//
//   normal    F_n  = 4/3 E* sqrt(R*) dn^(3/2)                       Eq. 2
//             F_nd = -2 sqrt(5/6) beta sqrt(S_n m*) v_n             Eq. 3, S_n = 2 E* sqrt(R* dn)  Eq. 8
//   tangential F_t = -S_t delta_t                                   Eq. 9, S_t = 8 G* sqrt(R* dn)  Eq. 11
//             F_td = -2 sqrt(5/6) beta sqrt(S_t m*) v_t             Eq. 10
//   Coulomb   |F_t + F_td| <= mu_s F_n, F_n the total normal force applied (with no_tension
//             clamped at 0, so that the friction impulse is mu_s x the normal impulse)
//   rolling   tau_i = -mu_r F_n l_i w_i/|w_i|  (EDEM's constant directional torque)
//
// delta_t is the tangential spring, the time integral of the tangential relative velocity at
// the contact point since the contact began. Each step it is first rotated into the current
// tangent plane (its normal component removed and its length kept), so that a contact that
// rolls over a sphere does not store a spurious normal stretch. When the spring force exceeds
// the Coulomb cap the spring is shortened to hold exactly the capped force (the slip) and
// damping does not act tangentially; otherwise spring plus damping is capped (as LIGGGHTS's
// history model does), so damping never loads the spring. 4/3 E* sqrt(R*) dn^(3/2) is
// evaluated as 2/3 S_n dn (no pow).
//
// Energies: stored elastic energy 8/15 E* sqrt(R*) dn^(5/2) = 2/5 F_n dn plus 1/2 S_t |delta_t|^2;
// damping dissipation (trapezoidal in the damping force, see below), friction dissipation mu F_n |slip| plus the
// rolling resistance's |tau| |w| dt, with the mid-step velocities this step sees. (The
// no-slip model is not exactly conservative: S_t changes with dn while the spring is held, so
// 1/2 S_t |delta_t|^2 is stored energy only to first order.)
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products on Vec3
#include <cmath>

#include "engine/material.hpp"

namespace bpmcal::engine {

struct HertzMindlinResult {
  Eigen::Vector3d force;       // on body i (N); body j gets -force
  Eigen::Vector3d torque_i;    // on body i (N m)
  Eigen::Vector3d torque_j;    // on body j (N m)
  double elastic_energy;       // stored in the contact after this step (J)
  double damping_loss;         // dissipated by damping this step (J)
  double friction_loss;        // dissipated by Coulomb slip this step (J)
};

// n: unit normal from j to i. dn > 0: overlap (m). li, lj: lever arms from the centres (m; lj
// unused for a wall): r - pc.lever dn, to the contact point r - dn/2 by default, or the radius
// (Interaction::lever_arm). r_star, m_star: equivalent radius (m) and mass (kg).
// v_rel: velocity of i relative to j at the contact point (m/s). wi, wj: angular velocities
// (rad/s) for rolling friction (wj ignored when has_j is false). shear: the tangential spring
// (m), updated in place. damping_force: the damping force on i of the previous step (N),
// replaced by this step's (for the energy account).
//
// Cost: sqrt(S m*) is evaluated as sqrt(2 E*) sqrt(m*) (R* dn)^(1/4) with sqrt(2 E*), sqrt(8 G*)
// precomputed per material pair, so a contact takes four square roots.
[[gnu::always_inline]] inline HertzMindlinResult hertz_mindlin(
    const PairConstants& pc, const Eigen::Vector3d& n, double dn, double li, double lj,
    double r_star, double m_star, const Eigen::Vector3d& v_rel, const Eigen::Vector3d& wi,
    const Eigen::Vector3d& wj, bool has_j, double dt, Eigen::Vector3d& shear,
    Eigen::Vector3d& damping_force) {
  HertzMindlinResult out;
  const double sq = std::sqrt(r_star * dn);
  const double sn = 2.0 * pc.e_star * sq;  // Eq. 8
  const double st = 8.0 * pc.g_star * sq;  // Eq. 11
  const double vn = v_rel.dot(n);
  const Eigen::Vector3d vt = v_rel - vn * n;
  const double fn_el = (2.0 / 3.0) * sn * dn;          // Eq. 2
  const double root = std::sqrt(m_star * sq);          // sqrt(m*) (R* dn)^(1/4)
  const double cn = pc.damping_n * root;               // = -2 sqrt(5/6) beta sqrt(S_n m*)
  double fn = fn_el - cn * vn;                          // Eq. 3
  Eigen::Vector3d fd = (-cn * vn) * n;                  // damping force on i, normal part
  if (pc.no_tension && fn < 0.0) {                      // non-adhesive: no pull
    fn = 0.0;
    fd = -fn_el * n;
  }

  // Rotate the spring into the current tangent plane, keeping its length.
  const double s2 = shear.squaredNorm();
  if (s2 > 0.0) {
    shear -= shear.dot(n) * n;
    const double r2 = shear.squaredNorm();
    if (r2 > 0.0) shear *= std::sqrt(s2 / r2);
  }
  shear += vt * dt;
  const double ct = pc.damping_t * root;  // = -2 sqrt(5/6) beta sqrt(S_t m*)
  const double cap = pc.friction * (fn > 0.0 ? fn : 0.0);
  double loss_fric = 0.0;
  Eigen::Vector3d ft = -st * shear;  // Eq. 9, the spring
  const double fs2 = ft.squaredNorm();
  if (fs2 > cap * cap) {
    // Sliding: the spring slips back to hold exactly mu_s F_n; the slip dissipates.
    const double fs = std::sqrt(fs2);
    const double keep = cap / fs;
    loss_fric = cap * (1.0 - keep) * fs / st;  // mu F_n x slip length
    shear *= keep;
    ft *= keep;
  } else {
    // Sticking: spring plus damping (Eq. 10), the sum capped at mu_s F_n without touching the
    // spring, so that damping never charges the spring with energy.
    Eigen::Vector3d total = ft - ct * vt;
    const double t2 = total.squaredNorm();
    if (t2 > cap * cap) total *= cap / std::sqrt(t2);
    fd += total - ft;
    ft = total;
  }
  // Damping work, trapezoidal in the force: velocity Verlet applies this step's force over the
  // half kicks either side of v_rel (the mid-step velocity), so booking (F_d,prev + F_d,now)/2
  // . v_rel dt sums exactly to the kinetic energy the damping removed.
  const double loss_damp = -0.5 * dt * (fd + damping_force).dot(v_rel);
  damping_force = fd;
  out.force = fn * n + ft;
  const Eigen::Vector3d nxft = n.cross(ft);
  out.torque_i = -li * nxft;
  out.torque_j = -lj * nxft;
  if (pc.rolling > 0.0 && fn > 0.0) {
    // Rolling resistance works against each body's own spin: loss |tau| |w| dt.
    const double wi2 = wi.squaredNorm();
    if (wi2 > 0.0) {
      const double wn = std::sqrt(wi2);
      out.torque_i -= (pc.rolling * fn * li / wn) * wi;
      loss_fric += pc.rolling * fn * li * wn * dt;
    }
    if (has_j) {
      const double wj2 = wj.squaredNorm();
      if (wj2 > 0.0) {
        const double wn = std::sqrt(wj2);
        out.torque_j -= (pc.rolling * fn * lj / wn) * wj;
        loss_fric += pc.rolling * fn * lj * wn * dt;
      }
    }
  }
  out.elastic_energy = 0.4 * fn_el * dn + 0.5 * st * shear.squaredNorm();
  out.damping_loss = loss_damp;
  out.friction_loss = loss_fric;
  return out;
}

}  // namespace bpmcal::engine
