#include "engine/material.hpp"

#include <cmath>

namespace bpmcal::engine {

double hertz_mindlin_beta(double e) {
  constexpr double pi = 3.14159265358979323846;
  const double l = std::log(e);
  return l / std::sqrt(l * l + pi * pi);  // thesis Eq. 7
}

MaterialTable::MaterialTable() {
  add(Material::rock(), Interaction::rock_rock());
  add(Material::steel(), Interaction::rock_steel());
  set_interaction(0, 1, Interaction::rock_steel());
}

void MaterialTable::clear() {
  materials_.clear();
  interactions_.clear();
  pairs_.clear();
}

long MaterialTable::find(const std::string& name) const {
  for (std::size_t i = 0; i < materials_.size(); ++i)
    if (materials_[i].name == name) return static_cast<long>(i);
  return -1;
}

std::uint32_t MaterialTable::add(const Material& m, const Interaction& with_self) {
  const std::size_t n = materials_.size();
  std::vector<Interaction> grown((n + 1) * (n + 1));
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) grown[a * (n + 1) + b] = interactions_[a * n + b];
  // A new material meets the others with its own self-interaction until told otherwise.
  for (std::size_t k = 0; k <= n; ++k) {
    grown[n * (n + 1) + k] = with_self;
    grown[k * (n + 1) + n] = with_self;
  }
  materials_.push_back(m);
  interactions_ = std::move(grown);
  rebuild_pairs();
  return static_cast<std::uint32_t>(n);
}

void MaterialTable::set_interaction(std::uint32_t a, std::uint32_t b, const Interaction& in) {
  interactions_[a * size() + b] = in;
  interactions_[b * size() + a] = in;
  rebuild_pairs();
}

void MaterialTable::rebuild_pairs() {
  const std::size_t n = materials_.size();
  pairs_.assign(n * n, {});
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) {
      const Material& ma = materials_[a];
      const Material& mb = materials_[b];
      const Interaction& in = interactions_[a * n + b];
      PairConstants& p = pairs_[a * n + b];
      // thesis Eq. 4
      p.e_star = 1.0 / ((1.0 - ma.poisson * ma.poisson) / ma.youngs_modulus() +
                        (1.0 - mb.poisson * mb.poisson) / mb.youngs_modulus());
      // Mindlin's equivalent shear modulus, as EDEM documents it.
      p.g_star = 1.0 / ((2.0 - ma.poisson) / ma.shear_modulus + (2.0 - mb.poisson) / mb.shear_modulus);
      p.damping = -2.0 * std::sqrt(5.0 / 6.0) * hertz_mindlin_beta(in.restitution);  // Eq. 3, 10
      p.damping_n = p.damping * std::sqrt(2.0 * p.e_star);
      p.damping_t = p.damping * std::sqrt(8.0 * p.g_star);
      p.friction = in.friction;
      p.rolling = in.rolling_friction;
      p.no_tension = in.no_tension;
    }
  }
}

}  // namespace bpmcal::engine
