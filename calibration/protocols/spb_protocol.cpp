#include "calibration/protocols/spb_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "engine/bond_damping.hpp"
#include "engine/bond_model.hpp"
#include "engine/geometry/overlap_check.hpp"
#include "engine/spatial_order.hpp"
#include "engine/world.hpp"

namespace bpmcal::calib {

using engine::Vec3;

std::string validate(const SpbOptions& o) {
  std::ostringstream os;
  if (std::string p = validate(o.press); !p.empty()) return p;
  if (!(o.dt_fraction > 0.0 && o.dt_fraction <= 1.0))
    os << "dt_fraction = " << o.dt_fraction << ": must be in (0, 1]";
  else if (!(o.mass_scale >= 1.0) || !std::isfinite(o.mass_scale))
    os << "mass_scale = " << o.mass_scale << ": must be at least 1";
  else if (!(o.local_damping >= 0.0 && o.local_damping < 1.0))
    os << "local_damping = " << o.local_damping << ": must be in [0, 1)";
  else if (!(o.overlap_tolerance >= 0.0 && o.overlap_tolerance < 1.0))
    os << "overlap_tolerance = " << o.overlap_tolerance << ": must be in [0, 1)";
  else if (!(o.split_fraction > 0.0 && o.split_fraction <= 1.0))
    os << "split_fraction = " << o.split_fraction << ": must be in (0, 1]";
  else if (!(o.skin_fraction > 0.0 && o.skin_fraction <= 2.0))
    os << "skin_fraction = " << o.skin_fraction << ": must be in (0, 2]";
  else if (!(o.blowup_speed >= 0.0) || !std::isfinite(o.blowup_speed))
    os << "blowup_speed = " << o.blowup_speed << ": must be >= 0 (m/s; 0 = automatic)";
  return os.str();
}

std::string validate_template(const ClusterTemplate& t, const SpbMaterial& m, const SpbOptions& o) {
  std::ostringstream os;
  if (t.size() < 2) {
    os << "cluster '" << t.name << "' has " << t.size() << " sphere(s): need at least 2";
    return os.str();
  }
  double rmax = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!(t.radii[k] > 0.0) || !std::isfinite(t.radii[k]) || !t.positions[k].allFinite()) {
      os << "cluster '" << t.name << "' sphere " << k + 1 << ": radius and centre must be finite, radius > 0";
      return os.str();
    }
    rmax = std::max(rmax, t.radii[k]);
  }
  const auto overlaps = engine::find_overlaps(t.positions, t.radii, o.overlap_tolerance);
  if (!overlaps.empty()) {
    const auto worst = *std::max_element(overlaps.begin(), overlaps.end(),
                                         [](const auto& a, const auto& b) { return a.relative < b.relative; });
    os << "cluster '" << t.name << "': spheres " << worst.i + 1 << " and " << worst.j + 1 << " overlap by "
       << 100.0 * worst.relative << " % of the smaller radius (" << overlaps.size()
       << " pair(s) above the tolerance " << 100.0 * o.overlap_tolerance << " %)";
    return os.str();
  }
  const auto& f = m.formation;
  if (f.radius_above_spheres) return os.str();  // EDEM's absolute bonded-disk radius (bond_formation.hpp)
  if (f.radius_mode == engine::BondFormationParams::RadiusMode::multiplier && f.radius_multiplier > 1.0) {
    os << "bond radius multiplier = " << f.radius_multiplier
       << ": a bond larger than the smaller sphere is not allowed (at most 1; radius_above_spheres = true allows it)";
  } else if (f.radius_mode == engine::BondFormationParams::RadiusMode::absolute && f.radius_absolute > rmax) {
    os << "bond radius = " << f.radius_absolute << " m: larger than the largest sphere of cluster '" << t.name
       << "' (" << rmax << " m; radius_above_spheres = true allows it)";
  }
  return os.str();
}

Eigen::Quaterniond uniform_rotation(double u1, double u2, double u3) {
  // Shoemake 1992: q = (sqrt(1-u1) sin 2 pi u2, sqrt(1-u1) cos 2 pi u2, sqrt(u1) sin 2 pi u3,
  // sqrt(u1) cos 2 pi u3) is uniform on the unit 3-sphere, hence a uniform rotation.
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const double t2 = 2.0 * std::numbers::pi * u2, t3 = 2.0 * std::numbers::pi * u3;
  Eigen::Quaterniond q(b * std::cos(t3), a * std::sin(t2), a * std::cos(t2), b * std::sin(t3));
  q.normalize();
  return q;
}

SpbResult run_spb_test(const ClusterTemplate& t, const SpbMaterial& m, const SpbOptions& o,
                       const SpbPlacement& p, bool keep_state) {
  SpbResult res;
  res.mass_scale = o.mass_scale;
  const std::size_t n = t.size();

  // 1. Orientation and scale.
  std::vector<Vec3> x(n);
  double zlo = std::numeric_limits<double>::infinity(), zhi = -zlo;
  Vec3 centre = Vec3::Zero();
  for (std::size_t k = 0; k < n; ++k) centre += t.positions[k];
  centre /= static_cast<double>(n);
  for (std::size_t k = 0; k < n; ++k) {
    x[k] = p.rotation * (t.positions[k] - centre);
    zlo = std::min(zlo, x[k].z() - t.radii[k]);
    zhi = std::max(zhi, x[k].z() + t.radii[k]);
  }
  const double scale = p.height_m > 0.0 ? p.height_m / (zhi - zlo) : 1.0;
  res.scale = scale;
  std::vector<double> r(n);
  double rmax = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    x[k] *= scale;
    r[k] = t.radii[k] * scale;
    rmax = std::max(rmax, r[k]);
  }
  zlo *= scale;
  zhi *= scale;

  // 2. The World.
  engine::World w;
  w.materials.clear();
  engine::Material rock = m.rock, steel = m.steel;
  rock.density *= o.mass_scale;  // the Rayleigh step sees the scaled density too
  const std::uint32_t mat_rock = w.materials.add(rock, m.rock_rock);
  // The plates touch a loose rock: the contact cannot pull (the lab's load cell never reads
  // tension from it), though Eq. 3's damping would when fragments fly off after breakage.
  engine::Interaction plate = m.rock_steel;
  plate.no_tension = true;
  const std::uint32_t mat_steel = w.materials.add(steel, plate);
  w.materials.set_interaction(mat_rock, mat_steel, plate);
  const auto order = engine::morton_order(x, 2.0 * rmax);  // cache-friendly sphere order
  for (std::uint32_t k : order) {
    w.spheres.add(x[k], r[k], rock.density, mat_rock, k);
    res.mass_kg += w.spheres.mass.back() / o.mass_scale;
  }
  // The rock's mass is its envelope's where the template knows it (cluster_template.hpp): the
  // lab weighs the whole rock, and the spheres hold only ~65 % of it.
  if (std::isfinite(t.envelope_volume)) res.mass_kg = m.rock.density * t.envelope_volume * scale * scale * scale;
  w.params.gravity = o.gravity ? Vec3(0.0, 0.0, -9.81) : Vec3::Zero();
  w.params.dt = 0.0;
  w.params.dt_fraction = o.dt_fraction;
  w.params.threads = 1;
  w.params.blowup_speed = o.blowup_speed;
  double rmin = std::numeric_limits<double>::infinity();
  for (double rk : r) rmin = std::min(rmin, rk);
  w.params.skin = o.skin_fraction * rmin;

  engine::Wall bottom = engine::Wall::infinite_plane(Vec3(0.0, 0.0, zlo), Vec3::UnitZ());
  bottom.name = "bottom plate";
  bottom.material = mat_steel;
  engine::Wall top = engine::Wall::infinite_plane(Vec3(0.0, 0.0, zhi), -Vec3::UnitZ());
  top.name = "top plate";
  top.material = mat_steel;
  const double gap0 = zhi - zlo;
  res.envelope_height_m = gap0;
  top.motion = press_motion(o.press, gap0);
  w.walls.push_back(bottom);
  w.walls.push_back(top);

  // 3. Bonds at t_bond = 0.
  engine::BondFormationParams formation = m.formation;
  formation.seed = p.strength_seed;
  auto model = engine::install_bonds(w, formation, m.bond);
  if (o.contacts_while_bonded)
    for (std::size_t b = 0; b < model->bonds.size(); ++b) w.include_pair(model->bonds.i[b], model->bonds.j[b]);
  if (o.local_damping > 0.0) engine::install_local_damping(w, o.local_damping);
  const engine::StepStatus init = w.initialise();
  res.spheres = n;
  res.bonds = model->bonds.size();
  res.dt = w.dt;

  // 4. Press.
  if (!init.ok) {
    res.press.ok = false;
    res.press.stop_reason = "unstable: " + init.message;
  } else {
    const engine::Bonds& bonds = model->bonds;
    const double split_fraction = o.split_fraction;
    res.press = run_plate_press(
        w, 1, 0, gap0, o.press, [&bonds]() { return static_cast<std::uint32_t>(bonds.broken_count()); },
        [&w, &bonds, split_fraction]() {
          return engine::analyse_fragments(w.spheres, bonds).largest_mass_fraction < split_fraction;
        });
  }
  res.record = std::move(res.press.record);
  res.press.record = SpbRecord{};
  res.record.mass_kg = res.mass_kg;
  res.record.mode = "";

  // 5. Fragments.
  res.fragments = engine::analyse_fragments(w.spheres, model->bonds);
  for (auto& fr : res.fragments.fragments) fr.mass /= o.mass_scale;
  res.fragments.total_mass /= o.mass_scale;
  res.broken_bonds = model->bonds.broken_count();
  res.breaks = model->bonds.breaks;
  for (const auto& b : res.breaks)
    (b.mode == engine::BreakMode::tension ? res.broken_tension : res.broken_shear) += 1;
  const double size = std::isfinite(res.press.height_m) ? res.press.height_m : gap0;
  res.t10 = res.fragments.t10(size);
  for (const auto& stg : w.stages) res.stage_seconds.emplace_back(stg.name, stg.seconds);
  if (keep_state) {
    res.final_x = w.spheres.x;
    res.final_r = w.spheres.radius;
    res.final_bonds = model->bonds;
  }
  return res;
}

}  // namespace bpmcal::calib
