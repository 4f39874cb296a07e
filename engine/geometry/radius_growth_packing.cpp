#include "engine/geometry/radius_growth_packing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/geometry/cell_grid.hpp"
#include "engine/geometry/overlap_check.hpp"

namespace bpmcal::engine {

Eigen::Vector3d random_point_in(const Container& c, double r, Rng& rng) {
  if (c.kind == Container::Kind::box) {
    Eigen::Vector3d p;
    for (int d = 0; d < 3; ++d) p[d] = rng.uniform(-c.half_extents[d] + r, c.half_extents[d] - r);
    return p;
  }
  const double lim = c.radius - r;
  for (;;) {
    const double x = rng.uniform(-lim, lim), y = rng.uniform(-lim, lim);
    if (x * x + y * y <= lim * lim) return {x, y, rng.uniform(-0.5 * c.height + r, 0.5 * c.height - r)};
  }
}

namespace {

// FIRE minimisation (Bitzek et al. 2006) of the harmonic overlap energy
// E = sum over pairs of (overlap)^2 / 2, unit masses and unit stiffness, so that lengths keep
// their units (m) and "time" is dimensionless. Inertia lets the bed rearrange collectively,
// which plain overlap projection does only by slow diffusion near jamming.
struct Fire {
  const Container& box;
  const std::vector<double>& r0;
  std::vector<Eigen::Vector3d>& x;
  CellGrid grid;
  double r0_max = 0.0;
  std::vector<Eigen::Vector3d> v, f;
  double dt = 0.1, alpha = 0.1;
  long since_negative = 0;
  static constexpr double dt_max = 0.5, alpha0 = 0.1;

  // One step at radius scale s; returns the largest relative overlap before the step.
  double step(double s) {
    const std::size_t n = x.size();
    if (v.size() != n) {
      v.assign(n, Eigen::Vector3d::Zero());
      f.assign(n, Eigen::Vector3d::Zero());
    }
    for (auto& fi : f) fi.setZero();
    grid.build(x, box.lo(), box.hi(), 2.0 * s * r0_max * 1.0001);
    double worst = 0.0;
    grid.for_each_pair([&](std::uint32_t i, std::uint32_t j) {
      const double ri = s * r0[i], rj = s * r0[j];
      const Eigen::Vector3d d = x[j] - x[i];
      const double dist2 = d.squaredNorm();
      const double sum = ri + rj;
      if (dist2 >= sum * sum) return;
      const double dist = std::sqrt(dist2);
      const double ov = sum - dist;
      worst = std::max(worst, ov / std::min(ri, rj));
      const Eigen::Vector3d nrm = dist > 1e-12 * sum ? Eigen::Vector3d(d / dist) : Eigen::Vector3d::UnitX();
      f[i] -= ov * nrm;
      f[j] += ov * nrm;
    });
    double p = 0.0, vn = 0.0, fn = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      p += f[i].dot(v[i]);
      vn += v[i].squaredNorm();
      fn += f[i].squaredNorm();
    }
    if (p > 0.0) {
      const double mix = fn > 0.0 ? std::sqrt(vn / fn) : 0.0;
      for (std::size_t i = 0; i < n; ++i) v[i] = (1.0 - alpha) * v[i] + alpha * mix * f[i];
      if (++since_negative > 5) {
        dt = std::min(dt * 1.1, dt_max);
        alpha *= 0.99;
      }
    } else {
      for (auto& vi : v) vi.setZero();
      dt *= 0.5;
      alpha = alpha0;
      since_negative = 0;
    }
    for (std::size_t i = 0; i < n; ++i) {
      v[i] += dt * f[i];
      x[i] += dt * v[i];
      const Eigen::Vector3d before = x[i];
      box.confine(x[i], s * r0[i]);
      if (x[i] != before) v[i].setZero();
    }
    return worst;
  }
};

double volume_of(const std::vector<double>& r, double s) {
  double v = 0.0;
  for (double ri : r) v += ri * ri * ri;
  return 4.0 / 3.0 * std::numbers::pi * v * s * s * s;
}

}  // namespace

PackingResult pack_radius_growth(const std::vector<double>& radii, const PackingOptions& opt, Rng& rng) {
  PackingResult res;
  const double vc = opt.container.volume();
  res.target_fraction = volume_of(radii, 1.0) / vc;
  if (radii.empty()) {
    res.reached = true;
    return res;
  }
  // A start at or above the target is a start at the target radii (s = 1 exactly).
  double s = opt.initial_fraction >= res.target_fraction ? 1.0 : std::cbrt(opt.initial_fraction / res.target_fraction);
  std::vector<Eigen::Vector3d> x(radii.size());
  for (std::size_t i = 0; i < radii.size(); ++i) x[i] = random_point_in(opt.container, s * radii[i], rng);

  Fire fire{opt.container, radii, x, {}, *std::max_element(radii.begin(), radii.end()), {}, {}};
  // Growth (when starting dilute): one FIRE step per growth step, growth waiting while the worst
  // overlap exceeds a loose tolerance. At the target scale, FIRE runs until the worst overlap is
  // below half of max_overlap (so that the last step cannot take a pair past it); when it has
  // not got there within `jam_patience` steps the bed is jammed and the radii back off by 0.5 %.
  const double loose = std::max(0.02, 2.0 * opt.max_overlap);
  const double strict = 0.5 * opt.max_overlap;
  double s_top = 1.0;
  long used = 0, at_scale = 0;
  bool done = false;
  while (used < opt.max_sweeps && !done) {
    const double worst = fire.step(s);
    ++used;
    if (s < s_top) {
      if (worst < loose) {
        s = std::min(s_top, s * (1.0 + opt.growth));
        ++res.growth_steps;
      }
      continue;
    }
    if (worst < strict) {
      done = true;
    } else if (++at_scale > opt.jam_patience) {
      s *= 0.995;
      s_top = s;
      at_scale = 0;
    }
  }
  const double s_good = s;
  std::vector<Eigen::Vector3d> x_good = x;
  res.sweeps = used;
  res.scale = s_good;
  res.positions = std::move(x_good);
  res.radii.resize(radii.size());
  for (std::size_t i = 0; i < radii.size(); ++i) res.radii[i] = s_good * radii[i];
  res.solid_fraction = volume_of(radii, s_good) / vc;
  res.max_overlap = max_relative_overlap(res.positions, res.radii);
  res.reached = done && (s_good >= 1.0) && res.max_overlap <= opt.max_overlap;
  return res;
}

}  // namespace bpmcal::engine
