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

BondStepStats bond_stage(Spheres& s, Bonds& bonds, const BondParams& p, double dt, double time,
                         int threads) {
  BondStepStats stats;
  const std::size_t nb = bonds.size();
  if (nb == 0) return stats;
  const bool damped = p.damping_ratio > 0.0;

  // Raw pointers: the compiler then knows the per-bond outputs do not alias the sphere state.
  const Vec3* __restrict x = s.x.data();
  const Vec3* __restrict v = s.v.data();
  const Vec3* __restrict w = s.w.data();
  const double* __restrict rad = s.radius.data();
  const double* __restrict inv_m = s.inv_mass.data();
  const double* __restrict inv_in = s.inv_inertia.data();
  const std::uint32_t* __restrict bi = bonds.i.data();
  const std::uint32_t* __restrict bj = bonds.j.data();
  const std::uint8_t* __restrict intact = bonds.intact.data();
  const double* __restrict brad = bonds.radius.data();
  const double* __restrict rest = bonds.rest_length.data();
  Vec3* __restrict nprev = bonds.n_prev.data();
  Vec3* __restrict bfs = bonds.fs.data();
  Vec3* __restrict bmb = bonds.mb.data();
  double* __restrict bmt = bonds.mt.data();
  double* __restrict bfn = bonds.fn.data();
  double* __restrict bsig = bonds.sigma.data();
  double* __restrict btau = bonds.tau.data();
  Vec3* __restrict ofj = bonds.out_force_j.data();
  Vec3* __restrict oti = bonds.out_torque_i.data();
  Vec3* __restrict otj = bonds.out_torque_j.data();
  double* __restrict odis = bonds.out_dissipated.data();
  const double kn = p.kn, ks = p.ks, zeta = p.damping_ratio;

  // 1-5: per-bond update into per-bond slots; every bond alone, so any schedule is exact.
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1 && nb >= kParallelBonds)
  for (std::size_t b = 0; b < nb; ++b) {
    if (!intact[b]) continue;
    const std::uint32_t i = bi[b], j = bj[b];
    const Vec3 dvec = x[j] - x[i];
    const double d = dvec.norm();
    const Vec3 n = dvec * (1.0 / d);
    const double li = rad[i] + 0.5 * (d - rad[i] - rad[j]);  // centre i -> x_c
    const double lj = d - li;                                 // x_c <- centre j
    const double rb = brad[b];
    const double area = kPi * rb * rb;      // A = pi Rb^2
    const double inertia = 0.25 * area * rb * rb;  // I = pi Rb^4 / 4
    const double polar = 2.0 * inertia;     // J = pi Rb^4 / 2

    // Relative motion is measured in the mid-step frame n_mid (halfway between the previous and
    // the current normal): with mid-step velocities this makes a rigid rotation of the pair
    // produce no load to second order in the step's rotation angle.
    const Vec3 n0 = nprev[b];
    const Vec3 nm = (n0 + n).normalized();
    const Vec3 vc = (v[j] + w[j].cross(-lj * nm)) - (v[i] + w[i].cross(li * nm));
    const double vn = vc.dot(nm);
    const Vec3 vs = vc - vn * nm;
    const Vec3 wr = w[j] - w[i];
    const double wt = wr.dot(nm);
    const Vec3 wb = wr - wt * nm;

    // 1. carry the stored vectors into the current frame (P&C 2004 sec. 2.3.2): the rotation
    //    taking n_prev onto n, then the pair's rigid spin about the normal
    const double phi = 0.5 * (w[i] + w[j]).dot(nm) * dt;
    const double c0 = n0.dot(n);
    const Vec3 k0 = n0.cross(n);
    Vec3 fs = spin(carry(bfs[b], c0, k0), n, phi);
    Vec3 mb = spin(carry(bmb[b], c0, k0), n, phi);

    // 2. increments, thesis Eq. 13-16 (P&C 2004 eq. 11-12), laid into the current shear plane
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

    // 4. maximum stresses, P&C 2004 eq. 13 (thesis Eq. 17-18): Rb/I = 2 Rb/J = 4/(pi Rb^3)
    const double inv_area = 1.0 / area;
    const double rb_over_i = 4.0 * inv_area / rb;
    bsig[b] = fn * inv_area + mb.norm() * rb_over_i;
    btau[b] = fs.norm() * inv_area + std::abs(mt) * 0.5 * rb_over_i;

    // loads on j, then the dashpots (5) on the output only
    Vec3 force_j = -fn * n + fs;
    Vec3 fs_out = fs;
    Vec3 moment_j = mb + mt * n;
    double dissipated = 0.0;
    if (damped) {
      const double m_red = 1.0 / (inv_m[i] + inv_m[j]);
      const double i_red = 1.0 / (inv_in[i] + inv_in[j]);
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
    ofj[b] = force_j;
    // shear acts at x_c: lever -lj n from j, +li n from i; normal force has no lever
    const Vec3 nxf = n.cross(fs_out);
    otj[b] = -lj * nxf + moment_j;
    oti[b] = -li * nxf - moment_j;
    odis[b] = dissipated;
  }

  // Breakage, serially in bond order.
  for (std::size_t b = 0; b < nb; ++b) {
    if (!bonds.intact[b]) continue;
    if (bonds.sigma[b] >= bonds.sigma_c[b] || bonds.tau[b] >= bonds.tau_c[b]) {
      const double rs = bonds.sigma[b] / bonds.sigma_c[b];
      const double rt = bonds.tau[b] / bonds.tau_c[b];
      const std::uint32_t i = bonds.i[b];
      const Vec3 dvec = s.x[bonds.j[b]] - s.x[i];
      const double d = dvec.norm();
      const double li = s.radius[i] + 0.5 * (d - s.radius[i] - s.radius[bonds.j[b]]);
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
    }
  }

  // Accumulate per sphere, its bonds in ascending order.
  const std::size_t ns = s.size();
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1 && nb >= kParallelBonds)
  for (std::size_t k = 0; k < ns; ++k) {
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    bool any = false;
    for (std::uint32_t a = bonds.adj_offset[k]; a < bonds.adj_offset[k + 1]; ++a) {
      const std::uint32_t b = bonds.adj[a];
      if (!bonds.intact[b]) continue;
      any = true;
      if (bonds.j[b] == k) {
        f += bonds.out_force_j[b];
        t += bonds.out_torque_j[b];
      } else {
        f -= bonds.out_force_j[b];
        t += bonds.out_torque_i[b];
      }
    }
    if (any) {
      s.f[k] += f;
      s.t[k] += t;
    }
  }

  if (damped) {
    for (std::size_t b = 0; b < nb; ++b)
      if (bonds.intact[b]) stats.dissipated += bonds.out_dissipated[b];
  }
  return stats;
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
