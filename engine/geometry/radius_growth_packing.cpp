#include "engine/geometry/radius_growth_packing.hpp"

#include <algorithm>
#include <array>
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
  Fire(const Container& c, const std::vector<double>& radii, std::vector<Eigen::Vector3d>& centres)
      : box(c), r0(radii), x(centres), r0_max(*std::max_element(radii.begin(), radii.end())) {}
  const Container& box;
  const std::vector<double>& r0;
  std::vector<Eigen::Vector3d>& x;
  CellGrid grid;
  double r0_max = 0.0;
  std::vector<Eigen::Vector3d> v, f;
  double dt = 0.1, alpha = 0.1;
  long since_negative = 0;
  static constexpr double dt_max = 0.5, alpha0 = 0.1;

  // Verlet pair list (Verlet 1967): pairs closer than r_i + r_j + skin, rebuilt from the cell
  // grid only when the largest displacement since the build (plus any radius growth) could have
  // used up the skin. Near convergence FIRE moves little, so most steps reuse the list and visit
  // ~10 pairs per sphere instead of the ~150 candidates of the 27 grid cells.
  std::vector<std::array<std::uint32_t, 2>> pairs;
  std::vector<Eigen::Vector3d> x_built;
  double s_built = -1.0;
  double skin = 0.0;  // (m)

  void rebuild(double s) {
    const double r_min = *std::min_element(r0.begin(), r0.end());
    skin = 2.0 * s * r_min;
    pairs.clear();
    grid.build(x, box.lo(), box.hi(), 2.0 * s * r0_max + skin);
    grid.for_each_pair([&](std::uint32_t i, std::uint32_t j) {
      const double cut = s * (r0[i] + r0[j]) + skin;
      if ((x[j] - x[i]).squaredNorm() < cut * cut) pairs.push_back({std::min(i, j), std::max(i, j)});
    });
    // Sorted pairs give a fixed summation order whatever the grid's visiting order.
    std::sort(pairs.begin(), pairs.end());
    x_built = x;
    s_built = s;
  }

  bool list_stale(double s) const {
    if (s_built < 0.0) return true;
    double d2 = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) d2 = std::max(d2, (x[i] - x_built[i]).squaredNorm());
    // Two spheres can approach by twice the largest displacement, and growth adds to both radii.
    return 2.0 * std::sqrt(d2) + 2.0 * (s - s_built) * r0_max > skin;
  }

  // One step at radius scale s; returns the largest relative overlap before the step.
  double step(double s) {
    const std::size_t n = x.size();
    if (v.size() != n) {
      v.assign(n, Eigen::Vector3d::Zero());
      f.assign(n, Eigen::Vector3d::Zero());
    }
    for (auto& fi : f) fi.setZero();
    if (list_stale(s)) rebuild(s);
    double worst = 0.0;
    for (const auto& [i, j] : pairs) {
      const double ri = s * r0[i], rj = s * r0[j];
      const Eigen::Vector3d d = x[j] - x[i];
      const double dist2 = d.squaredNorm();
      const double sum = ri + rj;
      if (dist2 >= sum * sum) continue;
      const double dist = std::sqrt(dist2);
      const double ov = sum - dist;
      worst = std::max(worst, ov / std::min(ri, rj));
      const Eigen::Vector3d nrm = dist > 1e-12 * sum ? Eigen::Vector3d(d / dist) : Eigen::Vector3d::UnitX();
      f[i] -= ov * nrm;
      f[j] += ov * nrm;
    }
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

  Fire fire(opt.container, radii, x);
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
  res.sweeps = used;
  res.scale = s_good;
  res.positions = std::move(x);
  res.radii.resize(radii.size());
  for (std::size_t i = 0; i < radii.size(); ++i) res.radii[i] = s_good * radii[i];
  res.solid_fraction = volume_of(radii, s_good) / vc;
  res.max_overlap = max_relative_overlap(res.positions, res.radii);
  const Container inner = opt.container.shrunk(2.0 * s_good * *std::max_element(radii.begin(), radii.end()));
  if (inner.volume() > 0.0) {
    double v = 0.0;
    for (std::size_t i = 0; i < radii.size(); ++i)
      if (inner.contains(res.positions[i])) v += std::pow(res.radii[i], 3);
    res.interior_fraction = 4.0 / 3.0 * std::numbers::pi * v / inner.volume();
  }
  res.reached = done && (s_good >= 1.0) && res.max_overlap <= opt.max_overlap;
  return res;
}

}  // namespace bpmcal::engine
