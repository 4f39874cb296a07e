#include "engine/bond_time_step.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace bpmcal::engine {

BondTimeStep bond_time_step(const Spheres& s, const Bonds& bonds, const BondParams& p) {
  const std::size_t n = s.size();
  std::vector<double> kt(n, 0.0), kr(n, 0.0);
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    if (!bonds.intact[b]) continue;
    const std::uint32_t i = bonds.i[b], j = bonds.j[b];
    const BondSection sec = bond_section(bonds.radius[b]);
    const double d = (s.x[j] - s.x[i]).norm();
    const double li = s.radius[i] + 0.5 * (d - s.radius[i] - s.radius[j]);
    const double lj = d - li;
    const double k_trans = (p.kn + p.ks) * sec.area;
    const double k_rot = p.kn * sec.inertia + p.ks * sec.polar;
    kt[i] += k_trans;
    kt[j] += k_trans;
    kr[i] += k_rot + p.ks * sec.area * li * li;
    kr[j] += k_rot + p.ks * sec.area * lj * lj;
  }
  BondTimeStep out;
  for (std::size_t k = 0; k < n; ++k) {
    if (kt[k] > 0.0 && s.inv_mass[k] > 0.0) {
      const double dt = std::sqrt(s.mass[k] / kt[k]);
      if (dt < out.dt) out = {dt, k, false};
    }
    if (kr[k] > 0.0 && s.inv_inertia[k] > 0.0) {
      const double dt = std::sqrt(s.inertia[k] / kr[k]);
      if (dt < out.dt) out = {dt, k, true};
    }
  }
  const double z = p.damping_ratio;
  if (z > 0.0 && std::isfinite(out.dt)) out.dt *= std::sqrt(1.0 + z * z) - z;
  return out;
}

double combined_time_step(double rayleigh_dt, double rayleigh_fraction, const BondTimeStep& bond) {
  return std::min(rayleigh_fraction * rayleigh_dt, bond.dt);
}

}  // namespace bpmcal::engine
