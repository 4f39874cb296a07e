#include "engine/parallel_bond.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace bpmcal::engine {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Below this many bonds the OpenMP fork costs more than it saves.
constexpr std::size_t kParallelBonds = 2048;

// Bonds evaluated at once by the vectorised kernel (the staged block stays in L1).
constexpr std::size_t kBondBlock = 64;

// Segments (Bonds::segment_begin) shorter than this join the next: a segment's blocks are cut at
// its ends, and many short segments would leave the blocks part empty.
constexpr std::size_t kMinSegmentBonds = 1024;

}  // namespace

std::string validate(const BondParams& p) {
  std::ostringstream os;
  if (!(p.kn > 0.0) || !std::isfinite(p.kn)) {
    os << "kn = " << p.kn << ": must be > 0 (N/m^3)";
  } else if (!(p.ks > 0.0) || !std::isfinite(p.ks)) {
    os << "ks = " << p.ks << ": must be > 0 (N/m^3)";
  } else if (!(p.damping_ratio >= 0.0) || !(p.damping_ratio <= 1.0)) {
    os << "damping_ratio = " << p.damping_ratio << ": must be in [0, 1]";
  }
  return os.str();
}

BondSection bond_section(double rb) {
  const double r2 = rb * rb;
  return {kPi * r2, kPi * r2 * r2 / 4.0, kPi * r2 * r2 / 2.0};
}

std::size_t Bonds::add(const Spheres& s, std::uint32_t a, std::uint32_t b, double bond_radius,
                       double strength_sigma, double strength_tau) {
  if (a > b) std::swap(a, b);
  const Vec3 d = s.x[b] - s.x[a];
  const double len = d.norm();
  i.push_back(a);
  j.push_back(b);
  radius.push_back(bond_radius);
  inv_radius.push_back(1.0 / bond_radius);
  rest_length.push_back(len);
  sigma_c.push_back(strength_sigma);
  tau_c.push_back(strength_tau);
  intact.push_back(1);
  const Vec3 n = d / len;
  nx.push_back(n.x());
  ny.push_back(n.y());
  nz.push_back(n.z());
  for (auto* c : {&fn, &fsx, &fsy, &fsz, &mt, &mbx, &mby, &mbz, &sigma, &tau}) c->push_back(0.0);
  out_force_j.push_back(Vec3::Zero());
  out_torque_i.push_back(Vec3::Zero());
  out_torque_j.push_back(Vec3::Zero());
  ++intact_count;
  return i.size() - 1;
}

void Bonds::rebuild_adjacency(std::size_t sphere_count) {
  adj_offset.assign(sphere_count + 1, 0);
  for (std::size_t b = 0; b < size(); ++b) {
    ++adj_offset[i[b] + 1];
    ++adj_offset[j[b] + 1];
  }
  for (std::size_t s = 0; s < sphere_count; ++s) adj_offset[s + 1] += adj_offset[s];
  adj.assign(adj_offset[sphere_count], 0);
  std::vector<std::uint32_t> fill(adj_offset.begin(), adj_offset.end() - 1);
  // Bonds visited in ascending order, so each sphere's list is ascending.
  for (std::size_t b = 0; b < size(); ++b) {
    adj[fill[i[b]]++] = static_cast<std::uint32_t>(b);
    adj[fill[j[b]]++] = static_cast<std::uint32_t>(b);
  }
  rebuild_blocks();
}

bool Bonds::bonded(std::uint32_t a, std::uint32_t b) const {
  if (adj_offset.empty() || a + 1 >= adj_offset.size()) return false;
  for (std::uint32_t k = adj_offset[a]; k < adj_offset[a + 1]; ++k) {
    const std::uint32_t bond = adj[k];
    if (intact[bond] && (i[bond] == b || j[bond] == b)) return true;
  }
  return false;
}

namespace {

// One block: the staged kinematics of its bonds (gathered from the spheres by index), a copy of
// their state, and what the kernel computes. Components are separate arrays so that the kernel
// loop vectorises; the loop reads and writes nothing but this struct, so nothing may alias.
struct Block {
  // staged kinematics
  alignas(64) double dx[kBondBlock], dy[kBondBlock], dz[kBondBlock];     // x_j - x_i (m)
  alignas(64) double dvx[kBondBlock], dvy[kBondBlock], dvz[kBondBlock];  // v_j - v_i (m/s)
  alignas(64) double wix[kBondBlock], wiy[kBondBlock], wiz[kBondBlock];  // w_i (rad/s)
  alignas(64) double wjx[kBondBlock], wjy[kBondBlock], wjz[kBondBlock];  // w_j (rad/s)
  alignas(64) double dr[kBondBlock];    // R_i - R_j (m)
  alignas(64) double live[kBondBlock];  // 1 for an intact bond, 0 otherwise
  alignas(64) double im[kBondBlock], ii[kBondBlock];  // 1/m_i + 1/m_j, 1/I_i + 1/I_j (damping)
  // loads (zero where not applied: multiplied by the 0/1 flag)
  alignas(64) double fjx[kBondBlock], fjy[kBondBlock], fjz[kBondBlock];  // force on j (N)
  alignas(64) double tix[kBondBlock], tiy[kBondBlock], tiz[kBondBlock];  // torque on i (N m)
  alignas(64) double tjx[kBondBlock], tjy[kBondBlock], tjz[kBondBlock];  // torque on j (N m)
  alignas(64) double energy[kBondBlock], dissipated[kBondBlock];  // (J), zero unless applied
  // per bond: 1 where the loads apply (intact and holding), 1 where it breaks now, 1 where the
  // series and the Newton steps do not hold (see bond_law); `ok` below: 1 where the new state
  // is committed
  alignas(64) double apply[kBondBlock], breaks[kBondBlock], fast[kBondBlock];
  // the new normal
  alignas(64) double nx[kBondBlock], ny[kBondBlock], nz[kBondBlock];
  // between the two loops of bond_law: the step's kinematics
  alignas(64) double d[kBondBlock], li[kBondBlock], lj[kBondBlock], vn[kBondBlock];
  alignas(64) double vsx[kBondBlock], vsy[kBondBlock], vsz[kBondBlock], wt[kBondBlock];
  alignas(64) double wbx[kBondBlock], wby[kBondBlock], wbz[kBondBlock];
  alignas(64) double ux[kBondBlock], uy[kBondBlock], uz[kBondBlock];
  alignas(64) double cs[kBondBlock], sn[kBondBlock], ok[kBondBlock];
  // the state as it was before this step: the loops store the new state unconditionally (plain
  // stores; a conditional store becomes a masked store, slow on AMD cores), and the bonds whose
  // new state does not hold (ok = 0) get this back before their exact pass
  alignas(64) double n0x[kBondBlock], n0y[kBondBlock], n0z[kBondBlock];
  alignas(64) double fn0[kBondBlock], fs0x[kBondBlock], fs0y[kBondBlock], fs0z[kBondBlock];
  alignas(64) double mt0[kBondBlock], mb0x[kBondBlock], mb0y[kBondBlock], mb0z[kBondBlock];
  alignas(64) double sigma0[kBondBlock], tau0[kBondBlock];
};

struct Constants {
  double kn, ks, inv_kn, inv_ks, zeta, dt;
};

// Steps 1-5 of the header's design note for bonds [q0, q1) of a block; every bond is computed,
// the flags say what of it counts. Two loops (the kinematics of the step, then the loads) keep
// each loop body short enough for the processor to overlap iterations.
//
// Exact = false (the vectorised loops): divisions that depend only on the frame's turn in one
// step are replaced by their expansions, exact to rounding while the turn is small, and a bond
// outside that range is flagged in `fast` and not committed:
//  - the spin cos(phi), sin(phi) by Taylor series, exact to rounding for |phi| < 1e-2 (the next
//    terms are below 1e-16);
//  - 1/(1 + c0), c0 = n_prev . n, by two Newton steps from 1/2: relative error
//    ((1 - c0)/2)^4, below 1e-17 for 1 - c0 < 1e-4 (a turn below 0.8 deg per step).
// Exact = true (a flagged bond, alone): cos, sin and the division.
// The state arrays are restrict parameters: they alias neither each other nor the block, so the
// loops read and commit the state in place.
template <bool Exact>
__attribute__((always_inline)) inline void bond_kinematics(Block& __restrict k, double* __restrict snx,
                                                            double* __restrict sny,
                                                            double* __restrict snz, double dt,
                                                            int q0, int q1) {
  // iterations are independent bonds (the pragma spares the run-time alias checks)
#pragma GCC ivdep
  for (int q = q0; q < q1; ++q) {
    const double d2 = k.dx[q] * k.dx[q] + k.dy[q] * k.dy[q] + k.dz[q] * k.dz[q];
    const double d = std::sqrt(d2);
    const double inv_d = 1.0 / d;
    const double nx = k.dx[q] * inv_d, ny = k.dy[q] * inv_d, nz = k.dz[q] * inv_d;
    const double li = 0.5 * (d + k.dr[q]);  // centre i -> x_c: R_i + (d - R_i - R_j)/2
    const double lj = d - li;               // x_c <- centre j

    // Relative motion is measured in the mid-step frame n_mid (halfway between the previous and
    // the current normal): with mid-step velocities this makes a rigid rotation of the pair
    // produce no load to second order in the step's rotation angle.
    const double n0x = snx[q], n0y = sny[q], n0z = snz[q];
    const double c0 = n0x * nx + n0y * ny + n0z * nz;
    // |n0 + n|^2 = 2 (1 + c0); one Newton step of 1/sqrt from 1 normalises the half-sum to
    // O(alpha^4) for a frame turn alpha per step, without a square root or a division
    const double h = 0.25 * (3.0 - 0.5 * (1.0 + c0));
    const double mx = h * (n0x + nx), my = h * (n0y + ny), mz = h * (n0z + nz);
    // v_c = (v_j - v_i) - (lj w_j + li w_i) x n_mid: relative velocity at the bond centre
    const double ax = lj * k.wjx[q] + li * k.wix[q];
    const double ay = lj * k.wjy[q] + li * k.wiy[q];
    const double az = lj * k.wjz[q] + li * k.wiz[q];
    const double vcx = k.dvx[q] - (ay * mz - az * my);
    const double vcy = k.dvy[q] - (az * mx - ax * mz);
    const double vcz = k.dvz[q] - (ax * my - ay * mx);
    const double vn = vcx * mx + vcy * my + vcz * mz;
    const double wrx = k.wjx[q] - k.wix[q], wry = k.wjy[q] - k.wiy[q], wrz = k.wjz[q] - k.wiz[q];
    const double wt = wrx * mx + wry * my + wrz * mz;
    // the pair's rigid spin about the normal in this step
    const double phi = 0.5 * ((k.wix[q] + k.wjx[q]) * mx + (k.wiy[q] + k.wjy[q]) * my +
                              (k.wiz[q] + k.wjz[q]) * mz) * dt;
    const double a1 = 1.0 + c0;
    const bool small = (std::abs(phi) < 1e-2) & (1.0 - c0 < 1e-4);
    double inv_1c, cs, sn;
    {
      const double x1 = 0.5 * (2.0 - 0.5 * a1);  // Newton steps x' = x (2 - a x) from 1/2
      inv_1c = x1 * (2.0 - a1 * x1);
      const double p2 = phi * phi;
      cs = 1.0 - 0.5 * p2 * (1.0 - p2 * (1.0 / 12.0) * (1.0 - p2 * (1.0 / 30.0)));
      sn = phi * (1.0 - p2 * (1.0 / 6.0) * (1.0 - p2 * (1.0 / 20.0) * (1.0 - p2 * (1.0 / 42.0))));
    }
    if constexpr (Exact) {
      if (!small) {
        inv_1c = 1.0 / a1;
        cs = std::cos(phi);
        sn = std::sin(phi);
      }
    }
    k.nx[q] = nx;
    k.ny[q] = ny;
    k.nz[q] = nz;
    k.d[q] = d;
    k.li[q] = li;
    k.lj[q] = lj;
    k.vn[q] = vn;
    k.vsx[q] = vcx - vn * mx;  // shear part of v_c
    k.vsy[q] = vcy - vn * my;
    k.vsz[q] = vcz - vn * mz;
    k.wt[q] = wt;
    k.wbx[q] = wrx - wt * mx;  // bending part of w_j - w_i
    k.wby[q] = wry - wt * my;
    k.wbz[q] = wrz - wt * mz;
    k.cs[q] = cs;
    k.sn[q] = sn;
    k.ux[q] = (n0x + nx) * inv_1c;
    k.uy[q] = (n0y + ny) * inv_1c;
    k.uz[q] = (n0z + nz) * inv_1c;
    k.ok[q] = k.live[q] * ((Exact || small) ? 1.0 : 0.0);
    k.n0x[q] = n0x;
    k.n0y[q] = n0y;
    k.n0z[q] = n0z;
    snx[q] = nx;
    sny[q] = ny;
    snz[q] = nz;
  }
}

template <bool Damped>
__attribute__((always_inline)) inline void bond_loads(
    Block& __restrict k, const Constants& c, const double* __restrict srb, const double* __restrict sinv_rb,
    const double* __restrict srest, const double* __restrict ssigma_c,
    const double* __restrict stau_c, double* __restrict sfn, double* __restrict sfsx,
    double* __restrict sfsy, double* __restrict sfsz, double* __restrict smt,
    double* __restrict smbx, double* __restrict smby, double* __restrict smbz,
    double* __restrict ssigma, double* __restrict stau, int q0, int q1) {
  const double dt = c.dt;
  // iterations are independent bonds (the pragma spares the run-time alias checks)
#pragma GCC ivdep
  for (int q = q0; q < q1; ++q) {
    const double nx = k.nx[q], ny = k.ny[q], nz = k.nz[q];
    const double rb = srb[q];
    const double rb2 = rb * rb;
    const double area = kPi * rb2;             // A = pi Rb^2
    const double inertia = 0.25 * area * rb2;  // I = pi Rb^4 / 4
    const double polar = 2.0 * inertia;        // J = pi Rb^4 / 2
    const double inv_rb = sinv_rb[q];

    // 1. carry the stored vectors into the current frame (P&C 2004): the rotation taking n_prev
    //    onto n, which for v perpendicular to n_prev is v' = v - (n . v) (n_prev + n)/(1 + c0)
    //    (the frame never turns by ~180 deg in one step), then the pair's rigid spin about the
    //    normal by phi, v'' = cos(phi) v' + sin(phi) n x v'
    const double ux = k.ux[q], uy = k.uy[q], uz = k.uz[q], cs = k.cs[q], sn = k.sn[q];
    const auto turn = [&](double vx, double vy, double vz, double& ox, double& oy, double& oz) {
      const double t = nx * vx + ny * vy + nz * vz;
      const double px = vx - t * ux, py = vy - t * uy, pz = vz - t * uz;
      ox = cs * px + sn * (ny * pz - nz * py);
      oy = cs * py + sn * (nz * px - nx * pz);
      oz = cs * pz + sn * (nx * py - ny * px);
    };
    double fsx, fsy, fsz, mbx, mby, mbz;
    const double fs0x = sfsx[q], fs0y = sfsy[q], fs0z = sfsz[q];
    const double mb0x = smbx[q], mb0y = smby[q], mb0z = smbz[q];
    turn(fs0x, fs0y, fs0z, fsx, fsy, fsz);
    turn(mb0x, mb0y, mb0z, mbx, mby, mbz);

    // 2. increments, thesis Eq. 13-16 (P&C 2004), laid into the current shear plane (the
    //    projection also removes the increments' tilt and the rounding drift)
    const double vsx = k.vsx[q], vsy = k.vsy[q], vsz = k.vsz[q];
    const double wbx = k.wbx[q], wby = k.wby[q], wbz = k.wbz[q];
    const double wt = k.wt[q];
    const double cfs = -c.ks * area * dt, cmb = -c.kn * inertia * dt;
    fsx += cfs * vsx;
    fsy += cfs * vsy;
    fsz += cfs * vsz;
    mbx += cmb * wbx;
    mby += cmb * wby;
    mbz += cmb * wbz;
    const double fs_n = fsx * nx + fsy * ny + fsz * nz;
    fsx -= fs_n * nx;
    fsy -= fs_n * ny;
    fsz -= fs_n * nz;
    const double mb_n = mbx * nx + mby * ny + mbz * nz;
    mbx -= mb_n * nx;
    mby -= mb_n * ny;
    mbz -= mb_n * nz;
    const double mt0 = smt[q];
    const double mt = mt0 - c.ks * polar * dt * wt;

    // 3. normal force in total form (exact integral of thesis Eq. 12), tension positive
    const double fn = c.kn * area * (k.d[q] - srest[q]);

    // 4. maximum stresses, thesis Eq. 17-18 (P&C 2004), tension positive: Rb/I = 2 Rb/J =
    //    4/(pi Rb^3); the bond breaks when either reaches its strength
    const double inv_rb2 = inv_rb * inv_rb;
    const double inv_area = inv_rb2 * (1.0 / kPi);
    const double rb_over_i = 4.0 * inv_area * inv_rb;
    const double mb2 = mbx * mbx + mby * mby + mbz * mbz;
    const double fs2 = fsx * fsx + fsy * fsy + fsz * fsz;
    const double sigma = fn * inv_area + std::sqrt(mb2) * rb_over_i;
    const double tau = std::sqrt(fs2) * inv_area + std::abs(mt) * 0.5 * rb_over_i;
    // the flags as 0/1 numbers (products, not branches: the loop stays straight-line)
    const double ok = k.ok[q];
    const double breaks = ok * (((sigma >= ssigma_c[q]) | (tau >= stau_c[q])) ? 1.0 : 0.0);
    const double apply = ok - breaks;
    // stored energy fn^2/(2 kn A) + |fs|^2/(2 ks A) + |mb|^2/(2 kn I) + mt^2/(2 ks J), with
    // 1/I = 4/(A Rb^2) and 1/J = 2/(A Rb^2)
    const double energy = 0.5 * inv_area *
                          ((fn * fn + 4.0 * mb2 * inv_rb2) * c.inv_kn +
                           (fs2 + 2.0 * mt * mt * inv_rb2) * c.inv_ks);

    // loads on j, then the dashpots (5) on the output only
    double fjx = fsx - fn * nx, fjy = fsy - fn * ny, fjz = fsz - fn * nz;
    double sox = fsx, soy = fsy, soz = fsz;
    double mjx = mbx + mt * nx, mjy = mby + mt * ny, mjz = mbz + mt * nz;
    double dissipated = 0.0;
    if constexpr (Damped) {
      // reduced mass and inertia; 0 when both spheres are fixed (nothing to damp)
      const double m_red = k.im[q] > 0.0 ? 1.0 / (k.im[q] > 0.0 ? k.im[q] : 1.0) : 0.0;
      const double i_red = k.ii[q] > 0.0 ? 1.0 / (k.ii[q] > 0.0 ? k.ii[q] : 1.0) : 0.0;
      const double z2 = 2.0 * c.zeta;
      const double cn = z2 * std::sqrt(c.kn * area * m_red);
      const double cv = z2 * std::sqrt(c.ks * area * m_red);
      const double cb = z2 * std::sqrt(c.kn * inertia * i_red);
      const double ct = z2 * std::sqrt(c.ks * polar * i_red);
      const double vn = k.vn[q];
      fjx += -cn * vn * nx - cv * vsx;
      fjy += -cn * vn * ny - cv * vsy;
      fjz += -cn * vn * nz - cv * vsz;
      sox -= cv * vsx;
      soy -= cv * vsy;
      soz -= cv * vsz;
      mjx += -cb * wbx - ct * wt * nx;
      mjy += -cb * wby - ct * wt * ny;
      mjz += -cb * wbz - ct * wt * nz;
      dissipated = (cn * vn * vn + cv * (vsx * vsx + vsy * vsy + vsz * vsz) +
                    cb * (wbx * wbx + wby * wby + wbz * wbz) + ct * wt * wt) * dt;
    }
    // shear acts at x_c: lever -lj n from j, +li n from i; the normal force has no lever
    const double li = k.li[q], lj = k.lj[q];
    const double nfx = ny * soz - nz * soy, nfy = nz * sox - nx * soz, nfz = nx * soy - ny * sox;
    k.fjx[q] = apply * fjx;
    k.fjy[q] = apply * fjy;
    k.fjz[q] = apply * fjz;
    k.tix[q] = apply * (-li * nfx - mjx);
    k.tiy[q] = apply * (-li * nfy - mjy);
    k.tiz[q] = apply * (-li * nfz - mjz);
    k.tjx[q] = apply * (-lj * nfx + mjx);
    k.tjy[q] = apply * (-lj * nfy + mjy);
    k.tjz[q] = apply * (-lj * nfz + mjz);
    k.energy[q] = apply * energy;
    k.dissipated[q] = apply * dissipated;
    k.apply[q] = apply;
    k.breaks[q] = breaks;
    k.fast[q] = k.live[q] - ok;
    // the new state, unconditionally; the old one aside for the bonds where it does not hold
    k.fn0[q] = sfn[q];
    k.fs0x[q] = fs0x;
    k.fs0y[q] = fs0y;
    k.fs0z[q] = fs0z;
    k.mt0[q] = mt0;
    k.mb0x[q] = mb0x;
    k.mb0y[q] = mb0y;
    k.mb0z[q] = mb0z;
    k.sigma0[q] = ssigma[q];
    k.tau0[q] = stau[q];
    sfn[q] = fn;
    sfsx[q] = fsx;
    sfsy[q] = fsy;
    sfsz[q] = fsz;
    smt[q] = mt;
    smbx[q] = mbx;
    smby[q] = mby;
    smbz[q] = mbz;
    ssigma[q] = sigma;
    stau[q] = tau;
  }
}

// The state of a block's first bond.
struct StateRefs {
  const double *rb, *inv_rb, *rest, *sigma_c, *tau_c;
  double *nx, *ny, *nz, *fn, *fsx, *fsy, *fsz, *mt, *mbx, *mby, *mbz, *sigma, *tau;
};

StateRefs state_refs(Bonds& b, std::size_t b0) {
  return {b.radius.data() + b0, b.inv_radius.data() + b0, b.rest_length.data() + b0,
          b.sigma_c.data() + b0, b.tau_c.data() + b0, b.nx.data() + b0, b.ny.data() + b0,
          b.nz.data() + b0, b.fn.data() + b0, b.fsx.data() + b0, b.fsy.data() + b0,
          b.fsz.data() + b0, b.mt.data() + b0, b.mbx.data() + b0, b.mby.data() + b0,
          b.mbz.data() + b0, b.sigma.data() + b0, b.tau.data() + b0};
}

template <bool Damped, bool Exact>
__attribute__((always_inline)) inline void bond_law(Block& k, const StateRefs& r,
                                                     const Constants& c, int q0, int q1) {
  bond_kinematics<Exact>(k, r.nx, r.ny, r.nz, c.dt, q0, q1);
  bond_loads<Damped>(k, c, r.rb, r.inv_rb, r.rest, r.sigma_c, r.tau_c, r.fn, r.fsx, r.fsy, r.fsz,
                     r.mt, r.mbx, r.mby, r.mbz, r.sigma, r.tau, q0, q1);
}

// The block, one instruction-set variant per CPU family (picked at run time).
__attribute__((target_clones("avx512f", "avx2", "default")))
void bond_block(Block& k, const StateRefs& r, const Constants& c, int m) {
  bond_law<false, false>(k, r, c, 0, m);
}
__attribute__((target_clones("avx512f", "avx2", "default")))
void bond_block_damped(Block& k, const StateRefs& r, const Constants& c, int m) {
  bond_law<true, false>(k, r, c, 0, m);
}

// Evaluates bonds [b0, b0 + m) of `bonds` into `k` and commits their state.
void evaluate_block(const Spheres& s, Bonds& bonds, const Constants& c, bool damped,
                    std::size_t b0, int m, Block& k) {
  const Vec3* __restrict x = s.x.data();
  const Vec3* __restrict v = s.v.data();
  const Vec3* __restrict w = s.w.data();
  const double* __restrict rad = s.radius.data();
  const std::uint32_t* __restrict bi = bonds.i.data() + b0;
  const std::uint32_t* __restrict bj = bonds.j.data() + b0;
  const std::uint8_t* __restrict intact = bonds.intact.data() + b0;
  for (int q = 0; q < m; ++q) {
    if (!intact[q]) {
      // a broken bond: harmless numbers, nothing is committed or applied
      k.dx[q] = 1.0;
      k.dy[q] = k.dz[q] = k.dvx[q] = k.dvy[q] = k.dvz[q] = 0.0;
      k.wix[q] = k.wiy[q] = k.wiz[q] = k.wjx[q] = k.wjy[q] = k.wjz[q] = k.dr[q] = 0.0;
      k.live[q] = 0.0;
      k.im[q] = k.ii[q] = 1.0;
      continue;
    }
    const std::uint32_t i = bi[q], j = bj[q];
    const Vec3 d = x[j] - x[i];
    const Vec3 dv = v[j] - v[i];
    k.dx[q] = d.x();
    k.dy[q] = d.y();
    k.dz[q] = d.z();
    k.dvx[q] = dv.x();
    k.dvy[q] = dv.y();
    k.dvz[q] = dv.z();
    k.wix[q] = w[i].x();
    k.wiy[q] = w[i].y();
    k.wiz[q] = w[i].z();
    k.wjx[q] = w[j].x();
    k.wjy[q] = w[j].y();
    k.wjz[q] = w[j].z();
    k.dr[q] = rad[i] - rad[j];
    k.live[q] = 1.0;
    if (damped) {
      k.im[q] = s.inv_mass[i] + s.inv_mass[j];
      k.ii[q] = s.inv_inertia[i] + s.inv_inertia[j];
    }
  }
  const StateRefs r = state_refs(bonds, b0);
  if (damped) bond_block_damped(k, r, c, m);
  else bond_block(k, r, c, m);
  // a bond whose new state does not hold (broken, or turning too fast for the expansions): its
  // state back as it was; the fast ones again, alone, exactly (rare)
  for (int q = 0; q < m; ++q) {
    if (k.ok[q] != 0.0) continue;
    r.nx[q] = k.n0x[q];
    r.ny[q] = k.n0y[q];
    r.nz[q] = k.n0z[q];
    r.fn[q] = k.fn0[q];
    r.fsx[q] = k.fs0x[q];
    r.fsy[q] = k.fs0y[q];
    r.fsz[q] = k.fs0z[q];
    r.mt[q] = k.mt0[q];
    r.mbx[q] = k.mb0x[q];
    r.mby[q] = k.mb0y[q];
    r.mbz[q] = k.mb0z[q];
    r.sigma[q] = k.sigma0[q];
    r.tau[q] = k.tau0[q];
    if (k.fast[q] == 0.0) continue;
    if (damped) bond_law<true, true>(k, r, c, q, q + 1);
    else bond_law<false, true>(k, r, c, q, q + 1);
  }
  // the partial sums below read whole groups of 8
  for (std::size_t q = static_cast<std::size_t>(m); q < (static_cast<std::size_t>(m) + 7) / 8 * 8; ++q)
    k.energy[q] = k.dissipated[q] = 0.0;
}

// Energy and dissipation of a block, summed in a fixed order (8 lanes, then the lanes in
// order), the same whichever thread runs it.
void block_sums(const Block& k, int m, double& energy, double& dissipated) {
  double e[8] = {}, d[8] = {};
  for (int q = 0; q < m; q += 8)
    for (int l = 0; l < 8; ++l) {
      e[l] += k.energy[q + l];
      d[l] += k.dissipated[q + l];
    }
  energy = ((e[0] + e[1]) + (e[2] + e[3])) + ((e[4] + e[5]) + (e[6] + e[7]));
  dissipated = ((d[0] + d[1]) + (d[2] + d[3])) + ((d[4] + d[5]) + (d[6] + d[7]));
}

}  // namespace

namespace {

// Evaluates block `blk` and adds its loads straight to the spheres, in bond order; a run of bonds
// of the same sphere i (bonds sorted by i) keeps f[i] and t[i] in registers: the additions are
// the same, in the same order, as one at a time through memory. Breaking bonds are counted, not
// recorded (bond_stage records them afterwards, in bond order).
void evaluate_and_apply(Spheres& s, Bonds& bonds, const Constants& c, bool damped, std::size_t blk,
                        Block& k) {
  const std::size_t b0 = bonds.block_begin[blk];
  const int m = static_cast<int>(bonds.block_begin[blk + 1] - b0);
  evaluate_block(s, bonds, c, damped, b0, m, k);
  Vec3* __restrict f = s.f.data();
  Vec3* __restrict t = s.t.data();
  const std::uint32_t* __restrict bi = bonds.i.data();
  const std::uint32_t* __restrict bj = bonds.j.data();
  std::uint32_t nbreak = 0;
  std::uint32_t cur = bi[b0];
  Vec3 fi = f[cur], ti = t[cur];
  for (int q = 0; q < m; ++q) {
    if (k.apply[q] == 0.0) {
      nbreak += k.breaks[q] != 0.0;  // a bond that breaks applies no load now
      continue;
    }
    const std::size_t b = b0 + static_cast<std::size_t>(q);
    const std::uint32_t i = bi[b], j = bj[b];
    if (i != cur) {
      f[cur] = fi;
      t[cur] = ti;
      cur = i;
      fi = f[i];
      ti = t[i];
    }
    const Vec3 fj(k.fjx[q], k.fjy[q], k.fjz[q]);
    fi -= fj;
    f[j] += fj;
    ti += Vec3(k.tix[q], k.tiy[q], k.tiz[q]);
    t[j] += Vec3(k.tjx[q], k.tjy[q], k.tjz[q]);
  }
  f[cur] = fi;
  t[cur] = ti;
  block_sums(k, m, bonds.block_energy[blk], bonds.block_dissipated[blk]);
  bonds.block_breaking[blk] = nbreak;
}

// Evaluates block `blk` into the bonds' output slots (the one-segment, several-thread path).
void evaluate_into_slots(const Spheres& s, Bonds& bonds, const Constants& c, bool damped,
                         std::size_t blk, Block& k) {
  const std::size_t b0 = bonds.block_begin[blk];
  const int m = static_cast<int>(bonds.block_begin[blk + 1] - b0);
  evaluate_block(s, bonds, c, damped, b0, m, k);
  std::uint32_t nbreak = 0;
  for (int q = 0; q < m; ++q) {
    const std::size_t b = b0 + static_cast<std::size_t>(q);
    if (k.apply[q] == 0.0) {
      nbreak += k.breaks[q] != 0.0;
      continue;
    }
    bonds.out_force_j[b] = Vec3(k.fjx[q], k.fjy[q], k.fjz[q]);
    bonds.out_torque_i[b] = Vec3(k.tix[q], k.tiy[q], k.tiz[q]);
    bonds.out_torque_j[b] = Vec3(k.tjx[q], k.tjy[q], k.tjz[q]);
  }
  block_sums(k, m, bonds.block_energy[blk], bonds.block_dissipated[blk]);
  bonds.block_breaking[blk] = nbreak;
}

// Every sphere adds the slots of its intact bonds in ascending bond order.
void gather_slots(Spheres& s, const Bonds& bonds, int threads) {
  const long n = static_cast<long>(s.size());
  const std::uint32_t* __restrict off = bonds.adj_offset.data();
  const std::uint32_t* __restrict adj = bonds.adj.data();
  const std::uint32_t* __restrict bi = bonds.i.data();
  const std::uint8_t* __restrict intact = bonds.intact.data();
  const Vec3* __restrict ofj = bonds.out_force_j.data();
  const Vec3* __restrict oti = bonds.out_torque_i.data();
  const Vec3* __restrict otj = bonds.out_torque_j.data();
  Vec3* __restrict f = s.f.data();
  Vec3* __restrict t = s.t.data();
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long q = 0; q < n; ++q) {
    if (off[q] == off[q + 1]) continue;
    Vec3 fq = f[q], tq = t[q];
    for (std::uint32_t r = off[q]; r < off[q + 1]; ++r) {
      const std::uint32_t b = adj[r];
      if (!intact[b]) continue;
      if (bi[b] == static_cast<std::uint32_t>(q)) {
        fq -= ofj[b];
        tq += oti[b];
      } else {
        fq += ofj[b];
        tq += otj[b];
      }
    }
    f[q] = fq;
    t[q] = tq;
  }
}

}  // namespace

void Bonds::rebuild_blocks() {
  const std::size_t n = size();
  segment_begin.assign(1, 0);
  segment_block.clear();
  block_begin.clear();
  // A split before bond b is valid when max over c < b of max(i_c, j_c) is below min over c >= b
  // of min(i_c, j_c): the bonds before and after then touch disjoint sets of spheres.
  std::vector<std::uint32_t> suffix_min(n + 1, std::numeric_limits<std::uint32_t>::max());
  for (std::size_t b = n; b-- > 0;) suffix_min[b] = std::min(suffix_min[b + 1], std::min(i[b], j[b]));
  std::uint32_t prefix_max = 0;
  for (std::size_t b = 1; b < n; ++b) {
    prefix_max = std::max(prefix_max, std::max(i[b - 1], j[b - 1]));
    if (prefix_max < suffix_min[b] && b - segment_begin.back() >= kMinSegmentBonds)
      segment_begin.push_back(static_cast<std::uint32_t>(b));
  }
  // a short last segment joins the one before (a union of segments is a segment)
  if (segment_begin.size() > 1 && n - segment_begin.back() < kMinSegmentBonds) segment_begin.pop_back();
  segment_begin.push_back(static_cast<std::uint32_t>(n));
  for (std::size_t g = 0; g + 1 < segment_begin.size(); ++g) {
    segment_block.push_back(static_cast<std::uint32_t>(block_begin.size()));
    for (std::size_t b = segment_begin[g]; b < segment_begin[g + 1]; b += kBondBlock)
      block_begin.push_back(static_cast<std::uint32_t>(b));
  }
  segment_block.push_back(static_cast<std::uint32_t>(block_begin.size()));
  const std::size_t blocks = block_begin.size();
  block_begin.push_back(static_cast<std::uint32_t>(n));
  block_energy.assign(blocks, 0.0);
  block_dissipated.assign(blocks, 0.0);
  block_breaking.assign(blocks, 0);
}

BondStepStats bond_stage(Spheres& s, Bonds& bonds, const BondParams& p, double dt, double time,
                         int threads) {
  BondStepStats stats;
  const std::size_t nb = bonds.size();
  if (nb == 0) return stats;
  if (bonds.block_begin.empty() || bonds.block_begin.back() != nb) bonds.rebuild_blocks();
  const Constants c{p.kn, p.ks, 1.0 / p.kn, 1.0 / p.ks, p.damping_ratio, dt};
  const bool damped = p.damping_ratio > 0.0;
  const std::size_t segments = bonds.segment_begin.size() - 1;
  const std::size_t blocks = bonds.block_begin.size() - 1;

  const auto record_break = [&](std::size_t b) {
    const std::uint32_t i = bonds.i[b];
    const Vec3 dvec = s.x[bonds.j[b]] - s.x[i];
    const double d = dvec.norm();
    const double li = s.radius[i] + 0.5 * (d - s.radius[i] - s.radius[bonds.j[b]]);
    const double rs = bonds.sigma[b] / bonds.sigma_c[b];
    const double rt = bonds.tau[b] / bonds.tau_c[b];
    BondBreak ev;
    ev.bond = b;
    ev.time = time;
    ev.mode = rs >= rt ? BreakMode::tension : BreakMode::shear;
    ev.position = s.x[i] + (li / d) * dvec;
    ev.sigma = bonds.sigma[b];
    ev.tau = bonds.tau[b];
    bonds.breaks.push_back(ev);
    bonds.intact[b] = 0;
    --bonds.intact_count;
    ++stats.broken_now;
  };
  // Breakage in bond order: the bonds whose new state holds a stress at its strength.
  const auto record_breaks = [&] {
    for (std::size_t blk = 0; blk < blocks; ++blk) {
      if (bonds.block_breaking[blk] == 0) continue;
      for (std::size_t b = bonds.block_begin[blk]; b < bonds.block_begin[blk + 1]; ++b)
        if (bonds.intact[b] &&
            (bonds.sigma[b] >= bonds.sigma_c[b] || bonds.tau[b] >= bonds.tau_c[b]))
          record_break(b);
    }
  };

  const bool parallel = threads > 1 && nb >= kParallelBonds;
  if (!parallel) {
    Block k;
    for (std::size_t blk = 0; blk < blocks; ++blk) evaluate_and_apply(s, bonds, c, damped, blk, k);
    record_breaks();
  } else if (segments > 1) {
    // Segments share no sphere: each thread adds whole segments' loads to the spheres.
    const long nseg = static_cast<long>(segments);
#pragma omp parallel num_threads(threads)
    {
      Block k;
#pragma omp for schedule(dynamic, 1)
      for (long g = 0; g < nseg; ++g)
        for (std::size_t blk = bonds.segment_block[g]; blk < bonds.segment_block[g + 1]; ++blk)
          evaluate_and_apply(s, bonds, c, damped, blk, k);
    }
    record_breaks();
  } else {
    // One segment: blocks evaluated in parallel into the bonds' output slots, breakage recorded
    // (the gather skips the bonds broken now), then every sphere sums its bonds' slots.
    if (bonds.adj_offset.size() != s.size() + 1) bonds.rebuild_adjacency(s.size());
    const long nblk = static_cast<long>(blocks);
#pragma omp parallel num_threads(threads)
    {
      Block k;
#pragma omp for schedule(static)
      for (long bl = 0; bl < nblk; ++bl) evaluate_into_slots(s, bonds, c, damped, static_cast<std::size_t>(bl), k);
    }
    record_breaks();
    gather_slots(s, bonds, threads);
  }
  // The totals: blocks in order within a segment, segments in order.
  for (std::size_t g = 0; g < segments; ++g) {
    double e = 0.0, dis = 0.0;
    for (std::size_t blk = bonds.segment_block[g]; blk < bonds.segment_block[g + 1]; ++blk) {
      e += bonds.block_energy[blk];
      dis += bonds.block_dissipated[blk];
    }
    stats.energy += e;
    stats.dissipated += dis;
  }
  return stats;
}

std::vector<std::size_t> broken_count_at(const Bonds& bonds, const std::vector<double>& times) {
  // breaks are appended in time order, so each count is an upper bound search
  std::vector<std::size_t> out;
  out.reserve(times.size());
  for (double t : times) {
    const auto it = std::upper_bound(bonds.breaks.begin(), bonds.breaks.end(), t,
                                     [](double v, const BondBreak& e) { return v < e.time; });
    out.push_back(static_cast<std::size_t>(it - bonds.breaks.begin()));
  }
  return out;
}

double bond_energy(const Bonds& bonds, const BondParams& p) {
  double e = 0.0;
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    if (!bonds.intact[b]) continue;
    const BondSection sec = bond_section(bonds.radius[b]);
    e += bonds.fn[b] * bonds.fn[b] / (2.0 * p.kn * sec.area) +
         bonds.shear_force(b).squaredNorm() / (2.0 * p.ks * sec.area) +
         bonds.mt[b] * bonds.mt[b] / (2.0 * p.ks * sec.polar) +
         bonds.bending_moment(b).squaredNorm() / (2.0 * p.kn * sec.inertia);
  }
  return e;
}

}  // namespace bpmcal::engine
