#include "engine/parallel_bond.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace bpmcal::engine {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Below this many bonds the OpenMP fork costs more than it saves.
constexpr std::size_t kParallelBonds = 2048;

// Bonds evaluated at once by the vectorised kernel (the staged block stays in L1).
constexpr std::size_t kBondBlock = 64;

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

// One block: the staged kinematics of its bonds (gathered from the spheres by index), the
// kernel's intermediates and the loads it applies. Components are separate arrays so that the
// kernel loop vectorises.
struct Block {
  // staged inputs
  alignas(64) double dx[kBondBlock], dy[kBondBlock], dz[kBondBlock];  // x_j - x_i (m)
  alignas(64) double dvx[kBondBlock], dvy[kBondBlock], dvz[kBondBlock];  // v_j - v_i (m/s)
  alignas(64) double wix[kBondBlock], wiy[kBondBlock], wiz[kBondBlock];  // w_i (rad/s)
  alignas(64) double wjx[kBondBlock], wjy[kBondBlock], wjz[kBondBlock];  // w_j (rad/s)
  alignas(64) double dr[kBondBlock];    // R_i - R_j (m)
  alignas(64) double live[kBondBlock];  // 1 for an intact bond, 0 otherwise
  alignas(64) double im[kBondBlock], ii[kBondBlock];  // 1/m_i + 1/m_j, 1/I_i + 1/I_j (damping)
  // the bonds' state before the step (copied: the loop then reads nothing that may alias)
  alignas(64) double rb[kBondBlock], rest[kBondBlock];  // bond radius, rest length (m)
  alignas(64) double n0x[kBondBlock], n0y[kBondBlock], n0z[kBondBlock];
  alignas(64) double fs0x[kBondBlock], fs0y[kBondBlock], fs0z[kBondBlock];
  alignas(64) double mb0x[kBondBlock], mb0y[kBondBlock], mb0z[kBondBlock], mt0[kBondBlock];
  // outputs
  alignas(64) double fjx[kBondBlock], fjy[kBondBlock], fjz[kBondBlock];  // force on j (N)
  alignas(64) double tix[kBondBlock], tiy[kBondBlock], tiz[kBondBlock];  // torque on i (N m)
  alignas(64) double tjx[kBondBlock], tjy[kBondBlock], tjz[kBondBlock];  // torque on j (N m)
  alignas(64) double energy[kBondBlock], dissipated[kBondBlock];        // (J)
  alignas(64) double fast[kBondBlock];  // 1 where the spin angle is too large for the series
  // the new state, and 1 where it is to be committed (an intact bond evaluated exactly)
  alignas(64) double nx[kBondBlock], ny[kBondBlock], nz[kBondBlock], fn[kBondBlock];
  alignas(64) double fsx[kBondBlock], fsy[kBondBlock], fsz[kBondBlock], mt[kBondBlock];
  alignas(64) double mbx[kBondBlock], mby[kBondBlock], mbz[kBondBlock];
  alignas(64) double sigma[kBondBlock], tau[kBondBlock], commit[kBondBlock];
};

struct Constants {
  double kn, ks, inv_kn, inv_ks, zeta, dt;
};

// Steps 1-5 of the header's design note for bonds [q0, q1) of a block. Every bond is computed;
// the state of an intact one is committed (selects, so the loop stays straight-line). Exact =
// false: the frame spin by its Taylor series, and a bond turning by |phi| >= 1e-2 in the step is
// flagged in `fast` and not committed; Exact = true: such a bond uses cos and sin.
template <bool Damped, bool Exact>
__attribute__((always_inline)) inline void bond_law(Block& k, const Constants& c,
                                                     int q0, int q1) {
  const double dt = c.dt;
  for (int q = q0; q < q1; ++q) {
    const double d2 = k.dx[q] * k.dx[q] + k.dy[q] * k.dy[q] + k.dz[q] * k.dz[q];
    const double d = std::sqrt(d2);
    const double inv_d = 1.0 / d;
    const double nx = k.dx[q] * inv_d, ny = k.dy[q] * inv_d, nz = k.dz[q] * inv_d;
    const double li = 0.5 * (d + k.dr[q]);  // centre i -> x_c: R_i + (d - R_i - R_j)/2
    const double lj = d - li;               // x_c <- centre j
    const double rb = k.rb[q];
    const double rb2 = rb * rb;
    const double area = kPi * rb2;             // A = pi Rb^2
    const double inertia = 0.25 * area * rb2;  // I = pi Rb^4 / 4
    const double polar = 2.0 * inertia;        // J = pi Rb^4 / 2
    const double inv_rb = 1.0 / rb;

    // Relative motion is measured in the mid-step frame n_mid (halfway between the previous and
    // the current normal): with mid-step velocities this makes a rigid rotation of the pair
    // produce no load to second order in the step's rotation angle.
    const double n0x = k.n0x[q], n0y = k.n0y[q], n0z = k.n0z[q];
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
    const double vsx = vcx - vn * mx, vsy = vcy - vn * my, vsz = vcz - vn * mz;
    const double wrx = k.wjx[q] - k.wix[q], wry = k.wjy[q] - k.wiy[q], wrz = k.wjz[q] - k.wiz[q];
    const double wt = wrx * mx + wry * my + wrz * mz;
    const double wbx = wrx - wt * mx, wby = wry - wt * my, wbz = wrz - wt * mz;

    // 1. carry the stored vectors into the current frame (P&C 2004): the rotation taking n_prev
    //    onto n, v' = c0 v + k x v + k (k . v) / (1 + c0) with k = n_prev x n (Rodrigues without
    //    normalising the axis; the frame never turns by ~180 deg in one step), then the pair's
    //    rigid spin about the normal by phi, v'' = cos(phi) v' + sin(phi) n x v'
    const double kx = n0y * nz - n0z * ny, ky = n0z * nx - n0x * nz, kz = n0x * ny - n0y * nx;
    const double inv_1c = 1.0 / (1.0 + c0);
    const double phi = 0.5 * ((k.wix[q] + k.wjx[q]) * mx + (k.wiy[q] + k.wjy[q]) * my +
                              (k.wiz[q] + k.wjz[q]) * mz) * dt;
    const bool series = std::abs(phi) < 1e-2;
    double cs, sn;
    {
      // Taylor series, exact to rounding below |phi| = 1e-2 (the next terms are below 1e-16)
      const double p2 = phi * phi;
      cs = 1.0 - 0.5 * p2 * (1.0 - p2 * (1.0 / 12.0) * (1.0 - p2 * (1.0 / 30.0)));
      sn = phi * (1.0 - p2 * (1.0 / 6.0) * (1.0 - p2 * (1.0 / 20.0) * (1.0 - p2 * (1.0 / 42.0))));
    }
    if constexpr (Exact) {
      if (!series) {
        cs = std::cos(phi);
        sn = std::sin(phi);
      }
    }
    const auto turn = [&](double vx, double vy, double vz, double& ox, double& oy, double& oz) {
      const double kv = (kx * vx + ky * vy + kz * vz) * inv_1c;
      const double ux = c0 * vx + (ky * vz - kz * vy) + kx * kv;
      const double uy = c0 * vy + (kz * vx - kx * vz) + ky * kv;
      const double uz = c0 * vz + (kx * vy - ky * vx) + kz * kv;
      ox = cs * ux + sn * (ny * uz - nz * uy);
      oy = cs * uy + sn * (nz * ux - nx * uz);
      oz = cs * uz + sn * (nx * uy - ny * ux);
    };
    double fsx, fsy, fsz, mbx, mby, mbz;
    const double fs0x = k.fs0x[q], fs0y = k.fs0y[q], fs0z = k.fs0z[q];
    const double mb0x = k.mb0x[q], mb0y = k.mb0y[q], mb0z = k.mb0z[q];
    turn(fs0x, fs0y, fs0z, fsx, fsy, fsz);
    turn(mb0x, mb0y, mb0z, mbx, mby, mbz);

    // 2. increments, thesis Eq. 13-16 (P&C 2004), laid into the current shear plane (the
    //    projection also removes the increments' tilt and the rounding drift)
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
    const double mt = k.mt0[q] - c.ks * polar * dt * wt;

    // 3. normal force in total form (exact integral of thesis Eq. 12), tension positive
    const double fn = c.kn * area * (d - k.rest[q]);

    // 4. maximum stresses, thesis Eq. 17-18 (P&C 2004), tension positive: Rb/I = 2 Rb/J =
    //    4/(pi Rb^3)
    const double inv_rb2 = inv_rb * inv_rb;
    const double inv_area = inv_rb2 * (1.0 / kPi);
    const double rb_over_i = 4.0 * inv_area * inv_rb;
    const double mb2 = mbx * mbx + mby * mby + mbz * mbz;
    const double fs2 = fsx * fsx + fsy * fsy + fsz * fsz;
    const double sigma = fn * inv_area + std::sqrt(mb2) * rb_over_i;
    const double tau = std::sqrt(fs2) * inv_area + std::abs(mt) * 0.5 * rb_over_i;
    // stored energy fn^2/(2 kn A) + |fs|^2/(2 ks A) + |mb|^2/(2 kn I) + mt^2/(2 ks J), with
    // 1/I = 4/(A Rb^2) and 1/J = 2/(A Rb^2)
    k.energy[q] = 0.5 * inv_area *
                  ((fn * fn + 4.0 * mb2 * inv_rb2) * c.inv_kn +
                   (fs2 + 2.0 * mt * mt * inv_rb2) * c.inv_ks);

    // loads on j, then the dashpots (5) on the output only
    double fjx = fsx - fn * nx, fjy = fsy - fn * ny, fjz = fsz - fn * nz;
    double sox = fsx, soy = fsy, soz = fsz;
    double mjx = mbx + mt * nx, mjy = mby + mt * ny, mjz = mbz + mt * nz;
    if constexpr (Damped) {
      // reduced mass and inertia; 0 when both spheres are fixed (nothing to damp)
      const double m_red = k.im[q] > 0.0 ? 1.0 / (k.im[q] > 0.0 ? k.im[q] : 1.0) : 0.0;
      const double i_red = k.ii[q] > 0.0 ? 1.0 / (k.ii[q] > 0.0 ? k.ii[q] : 1.0) : 0.0;
      const double z2 = 2.0 * c.zeta;
      const double cn = z2 * std::sqrt(c.kn * area * m_red);
      const double cv = z2 * std::sqrt(c.ks * area * m_red);
      const double cb = z2 * std::sqrt(c.kn * inertia * i_red);
      const double ct = z2 * std::sqrt(c.ks * polar * i_red);
      fjx += -cn * vn * nx - cv * vsx;
      fjy += -cn * vn * ny - cv * vsy;
      fjz += -cn * vn * nz - cv * vsz;
      sox -= cv * vsx;
      soy -= cv * vsy;
      soz -= cv * vsz;
      mjx += -cb * wbx - ct * wt * nx;
      mjy += -cb * wby - ct * wt * ny;
      mjz += -cb * wbz - ct * wt * nz;
      k.dissipated[q] = (cn * vn * vn + cv * (vsx * vsx + vsy * vsy + vsz * vsz) +
                         cb * (wbx * wbx + wby * wby + wbz * wbz) + ct * wt * wt) * dt;
    } else {
      k.dissipated[q] = 0.0;
    }
    // shear acts at x_c: lever -lj n from j, +li n from i; the normal force has no lever
    const double nfx = ny * soz - nz * soy, nfy = nz * sox - nx * soz, nfz = nx * soy - ny * sox;
    k.fjx[q] = fjx;
    k.fjy[q] = fjy;
    k.fjz[q] = fjz;
    k.tix[q] = -li * nfx - mjx;
    k.tiy[q] = -li * nfy - mjy;
    k.tiz[q] = -li * nfz - mjz;
    k.tjx[q] = -lj * nfx + mjx;
    k.tjy[q] = -lj * nfy + mjy;
    k.tjz[q] = -lj * nfz + mjz;

    // the new state, committed by commit_state where k.commit is set
    k.commit[q] = (k.live[q] != 0.0 && (Exact || series)) ? 1.0 : 0.0;
    k.fast[q] = (Exact || series) ? 0.0 : 1.0;
    k.nx[q] = nx;
    k.ny[q] = ny;
    k.nz[q] = nz;
    k.fsx[q] = fsx;
    k.fsy[q] = fsy;
    k.fsz[q] = fsz;
    k.mbx[q] = mbx;
    k.mby[q] = mby;
    k.mbz[q] = mbz;
    k.mt[q] = mt;
    k.fn[q] = fn;
    k.sigma[q] = sigma;
    k.tau[q] = tau;
  }
}

// dst[q] = src[q] where keep[q] is set, for q in [0, m).
__attribute__((always_inline)) inline void blend(double* __restrict dst,
                                                 const double* __restrict src,
                                                 const double* __restrict keep, int m) {
  for (int q = 0; q < m; ++q) dst[q] = keep[q] != 0.0 ? src[q] : dst[q];
}

// Copies the new state of bonds [b0, b0 + m) where k.commit is set.
__attribute__((always_inline)) inline void commit_state(const Block& k, Bonds& bonds,
                                                        std::size_t b0, int m) {
  blend(bonds.nx.data() + b0, k.nx, k.commit, m);
  blend(bonds.ny.data() + b0, k.ny, k.commit, m);
  blend(bonds.nz.data() + b0, k.nz, k.commit, m);
  blend(bonds.fn.data() + b0, k.fn, k.commit, m);
  blend(bonds.fsx.data() + b0, k.fsx, k.commit, m);
  blend(bonds.fsy.data() + b0, k.fsy, k.commit, m);
  blend(bonds.fsz.data() + b0, k.fsz, k.commit, m);
  blend(bonds.mt.data() + b0, k.mt, k.commit, m);
  blend(bonds.mbx.data() + b0, k.mbx, k.commit, m);
  blend(bonds.mby.data() + b0, k.mby, k.commit, m);
  blend(bonds.mbz.data() + b0, k.mbz, k.commit, m);
  blend(bonds.sigma.data() + b0, k.sigma, k.commit, m);
  blend(bonds.tau.data() + b0, k.tau, k.commit, m);
}

// The block, one instruction-set variant per CPU family (picked at run time).
__attribute__((target_clones("avx512f", "avx2", "default")))
void bond_block(Block& k, Bonds& bonds, const Constants& c, std::size_t b0, int m) {
  bond_law<false, false>(k, c, 0, m);
  commit_state(k, bonds, b0, m);
}
__attribute__((target_clones("avx512f", "avx2", "default")))
void bond_block_damped(Block& k, Bonds& bonds, const Constants& c, std::size_t b0, int m) {
  bond_law<true, false>(k, c, 0, m);
  commit_state(k, bonds, b0, m);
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
      // a broken bond: harmless numbers, nothing is committed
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
  const auto copy = [&](const std::vector<double>& from, double* to) {
    std::copy_n(from.data() + b0, m, to);
  };
  copy(bonds.radius, k.rb);
  copy(bonds.rest_length, k.rest);
  copy(bonds.nx, k.n0x);
  copy(bonds.ny, k.n0y);
  copy(bonds.nz, k.n0z);
  copy(bonds.fsx, k.fs0x);
  copy(bonds.fsy, k.fs0y);
  copy(bonds.fsz, k.fs0z);
  copy(bonds.mbx, k.mb0x);
  copy(bonds.mby, k.mb0y);
  copy(bonds.mbz, k.mb0z);
  copy(bonds.mt, k.mt0);
  if (damped) bond_block_damped(k, bonds, c, b0, m);
  else bond_block(k, bonds, c, b0, m);
  // a bond spinning too fast for the series: again, alone, with cos and sin (rare)
  for (int q = 0; q < m; ++q) {
    if (k.fast[q] == 0.0) continue;
    if (damped) bond_law<true, true>(k, c, q, q + 1);
    else bond_law<false, true>(k, c, q, q + 1);
    const std::size_t b = b0 + static_cast<std::size_t>(q);
    if (k.commit[q] == 0.0) continue;
    bonds.nx[b] = k.nx[q];
    bonds.ny[b] = k.ny[q];
    bonds.nz[b] = k.nz[q];
    bonds.fn[b] = k.fn[q];
    bonds.fsx[b] = k.fsx[q];
    bonds.fsy[b] = k.fsy[q];
    bonds.fsz[b] = k.fsz[q];
    bonds.mt[b] = k.mt[q];
    bonds.mbx[b] = k.mbx[q];
    bonds.mby[b] = k.mby[q];
    bonds.mbz[b] = k.mbz[q];
    bonds.sigma[b] = k.sigma[q];
    bonds.tau[b] = k.tau[q];
  }
}

}  // namespace

BondStepStats bond_stage(Spheres& s, Bonds& bonds, const BondParams& p, double dt, double time,
                         int threads) {
  BondStepStats stats;
  const std::size_t nb = bonds.size();
  if (nb == 0) return stats;
  const Constants c{p.kn, p.ks, 1.0 / p.kn, 1.0 / p.ks, p.damping_ratio, dt};
  const bool damped = p.damping_ratio > 0.0;
  const std::size_t blocks = (nb + kBondBlock - 1) / kBondBlock;

  const auto breaking = [&](std::size_t b) {
    return bonds.sigma[b] >= bonds.sigma_c[b] || bonds.tau[b] >= bonds.tau_c[b];
  };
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
  const auto block_range = [&](std::size_t blk, std::size_t& b0, int& m) {
    b0 = blk * kBondBlock;
    m = static_cast<int>(std::min<std::size_t>(kBondBlock, nb - b0));
  };

  if (threads <= 1 || nb < kParallelBonds) {
    // One thread: evaluate a block, then break and apply its bonds in bond order.
    Block k;
    Vec3* __restrict f = s.f.data();
    Vec3* __restrict t = s.t.data();
    for (std::size_t blk = 0; blk < blocks; ++blk) {
      std::size_t b0;
      int m;
      block_range(blk, b0, m);
      evaluate_block(s, bonds, c, damped, b0, m, k);
      double e = 0.0, dis = 0.0;
      for (int q = 0; q < m; ++q) {
        const std::size_t b = b0 + static_cast<std::size_t>(q);
        if (!bonds.intact[b]) continue;
        if (breaking(b)) {
          record_break(b);  // a bond that breaks applies no load in this step
          continue;
        }
        const std::uint32_t i = bonds.i[b], j = bonds.j[b];
        const Vec3 fj(k.fjx[q], k.fjy[q], k.fjz[q]);
        f[i] -= fj;
        f[j] += fj;
        t[i] += Vec3(k.tix[q], k.tiy[q], k.tiz[q]);
        t[j] += Vec3(k.tjx[q], k.tjy[q], k.tjz[q]);
        e += k.energy[q];
        dis += k.dissipated[q];
      }
      stats.energy += e;
      stats.dissipated += dis;
    }
    return stats;
  }

  // Several threads: blocks evaluated in parallel into the bonds' output slots.
  if (bonds.adj_offset.size() != s.size() + 1) bonds.rebuild_adjacency(s.size());
  bonds.block_energy.resize(blocks);
  bonds.block_dissipated.resize(blocks);
  bonds.block_breaking.resize(blocks);
  const long nblk = static_cast<long>(blocks);
#pragma omp parallel num_threads(threads)
  {
    Block k;
#pragma omp for schedule(static)
    for (long bl = 0; bl < nblk; ++bl) {
      const std::size_t blk = static_cast<std::size_t>(bl);
      std::size_t b0;
      int m;
      block_range(blk, b0, m);
      evaluate_block(s, bonds, c, damped, b0, m, k);
      double e = 0.0, dis = 0.0;
      std::uint32_t nbreak = 0;
      for (int q = 0; q < m; ++q) {
        const std::size_t b = b0 + static_cast<std::size_t>(q);
        if (!bonds.intact[b]) continue;
        if (breaking(b)) {
          ++nbreak;
          continue;
        }
        bonds.out_force_j[b] = Vec3(k.fjx[q], k.fjy[q], k.fjz[q]);
        bonds.out_torque_i[b] = Vec3(k.tix[q], k.tiy[q], k.tiz[q]);
        bonds.out_torque_j[b] = Vec3(k.tjx[q], k.tjy[q], k.tjz[q]);
        e += k.energy[q];
        dis += k.dissipated[q];
      }
      bonds.block_energy[blk] = e;
      bonds.block_dissipated[blk] = dis;
      bonds.block_breaking[blk] = nbreak;
    }
  }
  // Breakage in bond order, and the totals in block order.
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    stats.energy += bonds.block_energy[blk];
    stats.dissipated += bonds.block_dissipated[blk];
    if (bonds.block_breaking[blk] == 0) continue;
    std::size_t b0;
    int m;
    block_range(blk, b0, m);
    for (std::size_t b = b0; b < b0 + static_cast<std::size_t>(m); ++b)
      if (bonds.intact[b] && breaking(b)) record_break(b);
  }
  // Every sphere adds its intact bonds' loads in ascending bond order.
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
