#include "engine/bond_formation.hpp"

#include "engine/pair_search.hpp"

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
  // The engine's O(N) cell-grid search, sorted by (i, j).
  const PairIndexList list = pairs_within(s, contact_factor);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs(list.size());
  for (std::size_t k = 0; k < list.size(); ++k) pairs[k] = {list.i[k], list.j[k]};
  return pairs;
}

Bonds form_bonds(const Spheres& s, const BondFormationParams& p, const BondPairFilter& filter) {
  auto pairs = find_bond_pairs(s, p.contact_factor);  // already sorted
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
