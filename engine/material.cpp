#include "engine/material.hpp"

#include <cmath>
#include <algorithm>
#include <cstdio>

namespace bpmcal::engine {

double hertz_mindlin_beta(double e) {
  constexpr double pi = 3.14159265358979323846;
  if (e <= 0.0) return -1.0;  // the limit of Eq. 7 as e -> 0 (log e -> -inf)
  const double l = std::log(e);
  return l / std::sqrt(l * l + pi * pi);  // thesis Eq. 7
}

namespace {

// Restitution of a free Hertz impact with Eq. 3's damping of factor d, the total normal force
// clamped at zero. Scaled by the approach speed v0 and the length (m* v0^2 / k)^(2/5), with
// k = 4/3 E* sqrt(R*), the overlap x obeys x'' = -(x^(3/2) + d sqrt(3/2) x^(1/4) x') (Eq. 2, 3, 8:
// S_n = 3/2 k sqrt(x)), x(0) = 0, x'(0) = 1, whatever the materials, size and speed. Once the
// clamp engages on the way out it holds (the elastic term falls faster than the damping term)
// and the sphere flies off at its speed then; that speed is the restitution. Classical RK4 with
// step h; the kink of the clamp makes the error first order in h.
double clamped_restitution(double d, double h) {
  const double c = d * std::sqrt(1.5);
  const auto force = [c](double x, double v) {  // total normal force, unclamped
    if (x <= 0.0) return 0.0;
    const double s = std::sqrt(x);
    return x * s + c * std::sqrt(s) * v;
  };
  const auto acc = [&](double x, double v) { return -std::max(force(x, v), 0.0); };
  double x = 0.0, v = 1.0;
  for (int k = 0; k < 10000000; ++k) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    if (v < 0.0 && (x <= 0.0 || force(x, v) <= 0.0)) return -v;
  }
  return 0.0;
}

// Steps of 1/8000 and 1/16000 of the elastic contact time (~3.2), extrapolated (Richardson,
// first order): the restitution to better than 1e-5 relative down to e = 0.01.
double clamped_restitution(double d) {
  constexpr double h = 4e-4;
  return 2.0 * clamped_restitution(d, 0.5 * h) - clamped_restitution(d, h);
}

}  // namespace

double clamped_damping_factor(double e) {
  if (e >= 1.0) return 0.0;
  // The restitution falls monotonically with the factor (1 at 0, ~ 0.8/d^2 for large d):
  // bisection on [0, 16], 32 halvings (d to 4e-9, far below the integration error).
  double lo = 0.0, hi = 16.0;
  for (int k = 0; k < 32; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (clamped_restitution(mid) > e) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

std::string validate(const Interaction& in) {
  const auto fail = [](const char* field, double v, const std::string& rule) {
    char num[32];
    std::snprintf(num, sizeof num, "%.6g", v);
    return std::string(field) + " = " + num + ": " + rule;
  };
  if (!(in.friction >= 0.0) || !std::isfinite(in.friction)) return fail("friction", in.friction, "expected >= 0");
  if (!(in.rolling_friction >= 0.0) || !std::isfinite(in.rolling_friction))
    return fail("rolling_friction", in.rolling_friction, "expected >= 0");
  if (!(in.restitution >= 0.0 && in.restitution <= 1.0))
    return fail("restitution", in.restitution, "expected 0 <= restitution <= 1");
  if (in.clamped_damping == ClampedDamping::restitution) {
    if (!in.no_tension)
      return "clamped_damping = \"restitution\": needs no_tension = true (it solves the damping of the clamped force)";
    if (in.restitution < kMinClampedRestitution)
      return fail("restitution", in.restitution,
                  "expected >= 0.01 with clamped_damping = \"restitution\" (the damping a clamped contact needs "
                  "grows as 1/sqrt(e): 8.8 at 0.01, five times Eq. 3's critical value, beyond what an explicit step "
                  "resolves)");
  }
  return {};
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
      // Eq. 3, 10: -2 sqrt(5/6) beta, beta from Eq. 7; or, clamped, the factor that gives e.
      if (in.no_tension && in.clamped_damping == ClampedDamping::restitution) {
        // (solved once per restitution value: tens of ms each)
        auto it = clamped_factors_.find(in.restitution);
        if (it == clamped_factors_.end())
          it = clamped_factors_.emplace(in.restitution, clamped_damping_factor(in.restitution)).first;
        p.damping = it->second;
      } else {
        p.damping = -2.0 * std::sqrt(5.0 / 6.0) * hertz_mindlin_beta(in.restitution);
      }
      p.damping_n = p.damping * std::sqrt(2.0 * p.e_star);
      p.damping_t = p.damping * std::sqrt(8.0 * p.g_star);
      p.friction = in.friction;
      p.rolling = in.rolling_friction;
      p.no_tension = in.no_tension;
      p.lever = in.lever_arm == LeverArm::radius ? 0.0 : 0.5;
    }
  }
}

}  // namespace bpmcal::engine
