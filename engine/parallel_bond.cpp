#include "engine/parallel_bond.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace bpmcal::engine {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Below this many bonds the OpenMP fork costs more than it saves.
constexpr std::size_t kParallelBonds = 2048;

// Rotates v (perpendicular to a) by the rotation taking unit a onto unit b, given c = a . b and
// k = a x b: v' = c v + k x v + k (k . v) / (1 + c) (Rodrigues without normalising the axis).
// The bond frame never turns by ~180 deg in one step.
inline Vec3 carry(const Vec3& v, double c, const Vec3& k) {
  return c * v + k.cross(v) + k * (k.dot(v) / (1.0 + c));
}

// Rotation of v (perpendicular to unit n) about n by angle phi; for the tiny angles of one step,
// Taylor series exact to rounding (|phi| < 1e-2: the next terms are below 1e-16).
inline Vec3 spin(const Vec3& v, const Vec3& n, double phi) {
  double c, s;
  if (std::abs(phi) < 1e-2) {
    const double p2 = phi * phi;
    c = 1.0 - 0.5 * p2 * (1.0 - p2 / 12.0 * (1.0 - p2 / 30.0));
    s = phi * (1.0 - p2 / 6.0 * (1.0 - p2 / 20.0 * (1.0 - p2 / 42.0)));
  } else {
    c = std::cos(phi);
    s = std::sin(phi);
  }
  return c * v + s * n.cross(v);
}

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
  n_prev.push_back(d / len);
  fn.push_back(0.0);
  fs.push_back(Vec3::Zero());
  mt.push_back(0.0);
  mb.push_back(Vec3::Zero());
  sigma.push_back(0.0);
  tau.push_back(0.0);
  out_force_j.push_back(Vec3::Zero());
  out_torque_i.push_back(Vec3::Zero());
  out_torque_j.push_back(Vec3::Zero());
  out_dissipated.push_back(0.0);
  out_energy.push_back(0.0);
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

// One bond's update (steps 1-5 of the header's design note): advances its stored loads and
// stresses and returns the loads it applies this step.
struct BondLoads {
  Vec3 force_j;   // force on j; on i the opposite (N)
  Vec3 torque_i;  // (N m)
  Vec3 torque_j;  // (N m)
  double dissipated;  // by the bond dashpots this step (J)
  double energy;      // stored in the bond's springs after the update (J)
};

struct BondKernel {
  // Raw pointers: the compiler then knows the bond state does not alias the sphere state.
  const Vec3* __restrict x;
  const Vec3* __restrict v;
  const Vec3* __restrict w;
  const double* __restrict rad;
  const double* __restrict inv_m;
  const double* __restrict inv_in;
  const std::uint32_t* __restrict bi;
  const std::uint32_t* __restrict bj;
  const double* __restrict brad;
  const double* __restrict rest;
  Vec3* __restrict nprev;
  Vec3* __restrict bfs;
  Vec3* __restrict bmb;
  double* __restrict bmt;
  double* __restrict bfn;
  double* __restrict bsig;
  double* __restrict btau;
  double kn, ks, inv_kn, inv_ks, zeta, dt;
  bool damped;

  BondKernel(Spheres& s, Bonds& bonds, const BondParams& p, double step)
      : x(s.x.data()), v(s.v.data()), w(s.w.data()), rad(s.radius.data()),
        inv_m(s.inv_mass.data()), inv_in(s.inv_inertia.data()), bi(bonds.i.data()),
        bj(bonds.j.data()), brad(bonds.radius.data()), rest(bonds.rest_length.data()),
        nprev(bonds.n_prev.data()), bfs(bonds.fs.data()), bmb(bonds.mb.data()),
        bmt(bonds.mt.data()), bfn(bonds.fn.data()), bsig(bonds.sigma.data()),
        btau(bonds.tau.data()), kn(p.kn), ks(p.ks), inv_kn(1.0 / p.kn), inv_ks(1.0 / p.ks), zeta(p.damping_ratio), dt(step),
        damped(p.damping_ratio > 0.0) {}

  __attribute__((always_inline)) inline BondLoads operator()(std::size_t b) const {
    const std::uint32_t i = bi[b], j = bj[b];
    const Vec3 dvec = x[j] - x[i];
    const double d = dvec.norm();
    const Vec3 n = dvec * (1.0 / d);
    const double li = rad[i] + 0.5 * (d - rad[i] - rad[j]);  // centre i -> x_c
    const double lj = d - li;                                 // x_c <- centre j
    const double rb = brad[b];
    const double rb2 = rb * rb;
    const double area = kPi * rb2;             // A = pi Rb^2
    const double inertia = 0.25 * area * rb2;  // I = pi Rb^4 / 4
    const double polar = 2.0 * inertia;        // J = pi Rb^4 / 2
    const double inv_rb = 1.0 / rb;

    // Relative motion is measured in the mid-step frame n_mid (halfway between the previous and
    // the current normal): with mid-step velocities this makes a rigid rotation of the pair
    // produce no load to second order in the step's rotation angle.
    const Vec3 n0 = nprev[b];
    const double c0 = n0.dot(n);
    // |n0 + n|^2 = 2 (1 + c0); one Newton step of 1/sqrt from 1 normalises the half-sum to
    // O(alpha^4) for a frame turn alpha per step, without a square root or a division
    const Vec3 nh = 0.5 * (n0 + n);
    const Vec3 nm = (0.5 * (3.0 - 0.5 * (1.0 + c0))) * nh;
    const Vec3 vc = (v[j] + w[j].cross(-lj * nm)) - (v[i] + w[i].cross(li * nm));
    const double vn = vc.dot(nm);
    const Vec3 vs = vc - vn * nm;
    const Vec3 wr = w[j] - w[i];
    const double wt = wr.dot(nm);
    const Vec3 wb = wr - wt * nm;

    // 1. carry the stored vectors into the current frame (P&C 2004): the rotation
    //    taking n_prev onto n, then the pair's rigid spin about the normal
    const double phi = 0.5 * (w[i] + w[j]).dot(nm) * dt;
    const Vec3 k0 = n0.cross(n);
    Vec3 fs = spin(carry(bfs[b], c0, k0), n, phi);
    Vec3 mb = spin(carry(bmb[b], c0, k0), n, phi);

    // 2. increments, thesis Eq. 13-16 (P&C 2004), laid into the current shear plane
    const Vec3 dfs = (-ks * area * dt) * vs;
    const Vec3 dmb = (-kn * inertia * dt) * wb;
    fs += dfs;
    mb += dmb;
    fs -= fs.dot(n) * n;  // into the plane: the increments' tilt and the rounding drift
    mb -= mb.dot(n) * n;
    const double mt = bmt[b] - ks * polar * dt * wt;

    // 3. normal force in total form (exact integral of thesis Eq. 12), tension positive
    const double fn = kn * area * (d - rest[b]);

    nprev[b] = n;
    bfs[b] = fs;
    bmb[b] = mb;
    bmt[b] = mt;
    bfn[b] = fn;

    // 4. maximum stresses, thesis Eq. 17-18 (P&C 2004), tension positive: Rb/I = 2 Rb/J = 4/(pi Rb^3)
    const double inv_rb2 = inv_rb * inv_rb;
    const double inv_area = inv_rb2 * (1.0 / kPi);
    const double rb_over_i = 4.0 * inv_area * inv_rb;
    const double mb2 = mb.squaredNorm(), fs2 = fs.squaredNorm();
    bsig[b] = fn * inv_area + std::sqrt(mb2) * rb_over_i;
    btau[b] = std::sqrt(fs2) * inv_area + std::abs(mt) * 0.5 * rb_over_i;
    // stored energy fn^2/(2 kn A) + |fs|^2/(2 ks A) + |mb|^2/(2 kn I) + mt^2/(2 ks J),
    // with 1/I = 4/(A Rb^2) and 1/J = 2/(A Rb^2)
    const double energy = 0.5 * inv_area *
                          ((fn * fn + 4.0 * mb2 * inv_rb2) * inv_kn + (fs2 + 2.0 * mt * mt * inv_rb2) * inv_ks);

    // loads on j, then the dashpots (5) on the output only
    Vec3 force_j = -fn * n + fs;
    Vec3 fs_out = fs;
    Vec3 moment_j = mb + mt * n;
    double dissipated = 0.0;
    if (damped) {
      // reduced mass and inertia; 0 when both spheres are fixed (nothing to damp)
      const double im = inv_m[i] + inv_m[j], ii = inv_in[i] + inv_in[j];
      const double m_red = im > 0.0 ? 1.0 / im : 0.0;
      const double i_red = ii > 0.0 ? 1.0 / ii : 0.0;
      const double z2 = 2.0 * zeta;
      const double cn = z2 * std::sqrt(kn * area * m_red);
      const double cs = z2 * std::sqrt(ks * area * m_red);
      const double cb = z2 * std::sqrt(kn * inertia * i_red);
      const double ct = z2 * std::sqrt(ks * polar * i_red);
      const Vec3 fd_s = -cs * vs;
      force_j += -cn * vn * n + fd_s;
      fs_out += fd_s;
      moment_j += -cb * wb - ct * wt * n;
      dissipated = (cn * vn * vn + cs * vs.squaredNorm() + cb * wb.squaredNorm() + ct * wt * wt) * dt;
    }
    // shear acts at x_c: lever -lj n from j, +li n from i; normal force has no lever
    const Vec3 nxf = n.cross(fs_out);
    return {force_j, -li * nxf - moment_j, -lj * nxf + moment_j, dissipated, energy};
  }
};

}  // namespace

BondStepStats bond_stage(Spheres& s, Bonds& bonds, const BondParams& p, double dt, double time,
                         int threads) {
  BondStepStats stats;
  const std::size_t nb = bonds.size();
  if (nb == 0) return stats;
  const BondKernel kernel(s, bonds, p, dt);
  Vec3* __restrict f = s.f.data();
  Vec3* __restrict t = s.t.data();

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
  // Bond order for breakage and for every sphere's sum: the same additions, in the same order,
  // whichever path below runs, so the result does not depend on the thread count.
  const auto apply = [&](std::size_t b, const BondLoads& l) {
    if (bonds.sigma[b] >= bonds.sigma_c[b] || bonds.tau[b] >= bonds.tau_c[b]) {
      record_break(b);  // a bond that breaks applies no load in this step
      return;
    }
    const std::uint32_t i = bonds.i[b], j = bonds.j[b];
    f[i] -= l.force_j;
    f[j] += l.force_j;
    t[i] += l.torque_i;
    t[j] += l.torque_j;
    stats.dissipated += l.dissipated;
    stats.energy += l.energy;
  };

  if (threads <= 1 || nb < kParallelBonds) {
    // Fused: evaluate and apply bond by bond.
    for (std::size_t b = 0; b < nb; ++b)
      if (bonds.intact[b]) apply(b, kernel(b));
    return stats;
  }
  // Parallel: every bond evaluated alone into its slot, then applied serially in bond order.
  const std::uint8_t* __restrict intact = bonds.intact.data();
  Vec3* __restrict ofj = bonds.out_force_j.data();
  Vec3* __restrict oti = bonds.out_torque_i.data();
  Vec3* __restrict otj = bonds.out_torque_j.data();
  double* __restrict odis = bonds.out_dissipated.data();
  double* __restrict oen = bonds.out_energy.data();
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t b = 0; b < nb; ++b) {
    if (!intact[b]) continue;
    const BondLoads l = kernel(b);
    ofj[b] = l.force_j;
    oti[b] = l.torque_i;
    otj[b] = l.torque_j;
    odis[b] = l.dissipated;
    oen[b] = l.energy;
  }
  for (std::size_t b = 0; b < nb; ++b)
    if (bonds.intact[b]) apply(b, BondLoads{ofj[b], oti[b], otj[b], odis[b], oen[b]});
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
         bonds.fs[b].squaredNorm() / (2.0 * p.ks * sec.area) +
         bonds.mt[b] * bonds.mt[b] / (2.0 * p.ks * sec.polar) +
         bonds.mb[b].squaredNorm() / (2.0 * p.kn * sec.inertia);
  }
  return e;
}

}  // namespace bpmcal::engine
