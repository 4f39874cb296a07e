#include "engine/fragments.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace bpmcal::engine {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t a) {
    while (parent[a] != a) {
      parent[a] = parent[parent[a]];
      a = parent[a];
    }
    return a;
  }
  // The smaller root wins, so a component's root is its lowest index.
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) parent[b] = a; else parent[a] = b;
  }
};

FragmentAnalysis components(const std::vector<double>& mass, const std::vector<double>& volume,
                            const std::vector<std::uint8_t>& include, UnionFind& uf) {
  const std::size_t n = mass.size();
  FragmentAnalysis out;
  out.label.assign(n, FragmentAnalysis::npos32);
  std::vector<std::uint32_t> root_label(n, FragmentAnalysis::npos32);
  for (std::size_t k = 0; k < n; ++k) {
    if (!include.empty() && !include[k]) continue;
    const std::uint32_t r = uf.find(static_cast<std::uint32_t>(k));
    if (root_label[r] == FragmentAnalysis::npos32) {
      root_label[r] = static_cast<std::uint32_t>(out.fragments.size());
      Fragment f;
      f.first_sphere = static_cast<std::uint32_t>(k);
      out.fragments.push_back(f);
    }
    const std::uint32_t l = root_label[r];
    out.label[k] = l;
    Fragment& f = out.fragments[l];
    ++f.sphere_count;
    f.mass += mass[k];
    f.volume += volume[k];
  }
  double largest = 0.0;
  for (Fragment& f : out.fragments) {
    f.diameter = std::cbrt(6.0 * f.volume / kPi);
    out.total_mass += f.mass;
    largest = std::max(largest, f.mass);
  }
  out.largest_mass_fraction = out.total_mass > 0.0 ? largest / out.total_mass : 0.0;
  return out;
}

}  // namespace

double FragmentAnalysis::passing_fraction(double size) const {
  if (!(total_mass > 0.0)) return 0.0;
  double m = 0.0;
  for (const Fragment& f : fragments)
    if (f.diameter < size) m += f.mass;
  return m / total_mass;
}

double FragmentAnalysis::t10(double original_size) const {
  return 100.0 * passing_fraction(original_size / 10.0);
}

std::vector<double> FragmentAnalysis::size_distribution(const std::vector<double>& sizes) const {
  std::vector<double> out;
  out.reserve(sizes.size());
  for (double x : sizes) out.push_back(passing_fraction(x));
  return out;
}

FragmentAnalysis analyse_fragments(const Spheres& s, const Bonds& bonds,
                                   const std::vector<std::uint8_t>& include) {
  const std::size_t n = s.size();
  UnionFind uf(n);
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    if (!bonds.intact[b]) continue;
    if (!include.empty() && (!include[bonds.i[b]] || !include[bonds.j[b]])) continue;
    uf.unite(bonds.i[b], bonds.j[b]);
  }
  std::vector<double> volume(n);
  for (std::size_t k = 0; k < n; ++k) volume[k] = 4.0 / 3.0 * kPi * std::pow(s.radius[k], 3);
  return components(s.mass, volume, include, uf);
}

FragmentAnalysis analyse_components(const std::vector<double>& mass, const std::vector<double>& volume,
                                    const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges) {
  UnionFind uf(mass.size());
  for (const auto& [a, b] : edges) uf.unite(a, b);
  return components(mass, volume, {}, uf);
}

}  // namespace bpmcal::engine
