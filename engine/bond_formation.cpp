#include "engine/bond_formation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace bpmcal::engine {

std::string validate(const BondFormationParams& p) {
  std::ostringstream os;
  if (!(p.contact_factor >= 1.0) || !(p.contact_factor < 2.0)) {
    os << "contact_factor = " << p.contact_factor << ": must be in [1, 2)";
  } else if (p.radius_mode == BondFormationParams::RadiusMode::absolute &&
             (!(p.radius_absolute > 0.0) || !std::isfinite(p.radius_absolute))) {
    os << "radius_absolute = " << p.radius_absolute << ": must be > 0 (m)";
  } else if (p.radius_mode == BondFormationParams::RadiusMode::multiplier &&
             (!(p.radius_multiplier > 0.0) || !std::isfinite(p.radius_multiplier))) {
    os << "radius_multiplier = " << p.radius_multiplier << ": must be > 0";
  } else if (std::string e = validate(p.sigma_c); !e.empty()) {
    os << "sigma_c." << e;
  } else if (std::string e2 = validate(p.tau_c); !e2.empty()) {
    os << "tau_c." << e2;
  }
  return os.str();
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> find_bond_pairs(const Spheres& s,
                                                                      double contact_factor) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  const std::size_t n = s.size();
  if (n < 2) return pairs;
  Vec3 lo = s.x[0], hi = s.x[0];
  double rmax = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    lo = lo.cwiseMin(s.x[k]);
    hi = hi.cwiseMax(s.x[k]);
    rmax = std::max(rmax, s.radius[k]);
  }
  // Cell edge >= the largest possible bonding distance: every candidate lies in the 27 cells
  // around; coarsened for sparse sets so that the grid never outgrows the sphere count.
  double cell = 2.0 * contact_factor * rmax;
  Eigen::Array<long long, 3, 1> dims;
  for (;;) {
    dims = ((hi - lo) / cell).array().floor().cast<long long>() + 1;
    if (static_cast<double>(dims.x()) * static_cast<double>(dims.y()) * static_cast<double>(dims.z()) <=
        8.0 * static_cast<double>(n) + 64.0)
      break;
    cell *= 2.0;
  }
  const auto cell_of = [&](const Vec3& p) {
    const auto c = ((p - lo) / cell).array().floor().cast<long long>().min(dims - 1);
    return Eigen::Array<long long, 3, 1>(c);
  };
  const auto key = [&](const Eigen::Array<long long, 3, 1>& c) {
    return (c.z() * dims.y() + c.y()) * dims.x() + c.x();
  };
  std::vector<std::pair<long long, std::uint32_t>> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = {key(cell_of(s.x[k])), static_cast<std::uint32_t>(k)};
  std::sort(order.begin(), order.end());
  std::vector<long long> keys(n);
  for (std::size_t k = 0; k < n; ++k) keys[k] = order[k].first;

  for (std::size_t a = 0; a < n; ++a) {
    const Eigen::Array<long long, 3, 1> c = cell_of(s.x[a]);
    for (long long dz = -1; dz <= 1; ++dz)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dx = -1; dx <= 1; ++dx) {
          const Eigen::Array<long long, 3, 1> q(c.x() + dx, c.y() + dy, c.z() + dz);
          if ((q < 0).any() || (q >= dims).any()) continue;
          const long long kq = key(q);
          auto it = std::lower_bound(keys.begin(), keys.end(), kq);
          for (; it != keys.end() && *it == kq; ++it) {
            const std::uint32_t b = order[static_cast<std::size_t>(it - keys.begin())].second;
            if (b <= a) continue;
            const double reach = contact_factor * (s.radius[a] + s.radius[b]);
            if ((s.x[b] - s.x[a]).squaredNorm() < reach * reach)
              pairs.emplace_back(static_cast<std::uint32_t>(a), b);
          }
        }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

Bonds form_bonds(const Spheres& s, const BondFormationParams& p, const BondPairFilter& filter) {
  auto pairs = find_bond_pairs(s, p.contact_factor);
  if (filter) {
    pairs.erase(std::remove_if(pairs.begin(), pairs.end(),
                               [&](const auto& pr) { return !filter(pr.first, pr.second); }),
                pairs.end());
  }
  // Two independent streams so that changing one distribution leaves the other's draws alone.
  const std::vector<double> sc = sample_many(p.sigma_c, pairs.size(), p.seed);
  const std::vector<double> tc =
      sample_many(p.tau_c, pairs.size(), p.seed ^ 0x9E3779B97F4A7C15ULL);
  Bonds bonds;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto [a, b] = pairs[k];
    const double rb = p.radius_mode == BondFormationParams::RadiusMode::absolute
                          ? p.radius_absolute
                          : p.radius_multiplier * std::min(s.radius[a], s.radius[b]);
    bonds.add(s, a, b, rb, sc[k], tc[k]);
  }
  bonds.rebuild_adjacency(s.size());
  return bonds;
}

}  // namespace bpmcal::engine
