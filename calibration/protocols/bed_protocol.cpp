#include "calibration/protocols/bed_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "calibration/protocols/bed_deposition.hpp"
#include "engine/bond_damping.hpp"
#include "engine/bond_model.hpp"
#include "engine/spatial_order.hpp"
#include "rng/rng.hpp"
#include "rng/splitmix64.hpp"

namespace bpmcal::calib {

using engine::Vec3;

namespace {

// Independent seeds for the test's random streams: SplitMix64's finaliser over the stream's
// counter (rng/splitmix64.hpp).
std::uint64_t mix(std::uint64_t seed, std::uint64_t stream) {
  return splitmix64_mix(seed + kSplitMix64Gamma * (stream + 1));
}

double equivalent_diameter(const std::vector<double>& r) {
  double s = 0.0;
  for (double v : r) s += v * v * v;
  return 2.0 * std::cbrt(s);  // (6 V / pi)^(1/3) with V = 4/3 pi sum r^3
}

const char* target_name(BedTarget t) {
  switch (t) {
    case BedTarget::force: return "target force";
    case BedTarget::pressure: return "target pressure";
    case BedTarget::strain: return "target strain";
  }
  return "target";
}

void remove_stage(engine::World& w, const std::string& name) {
  std::erase_if(w.stages, [&](const engine::Stage& s) { return s.name == name; });
}

}  // namespace

std::string validate(const BedGeometry& g) {
  std::ostringstream os;
  if (!(g.die_diameter > 0.0) || !std::isfinite(g.die_diameter))
    os << "die_diameter = " << g.die_diameter << ": must be a positive length (m)";
  return os.str();
}

std::string validate(const BedFeed& f) {
  if (std::string msg = validate_feed(f.sieves); !msg.empty()) return "feed: " + msg;
  std::ostringstream os;
  if (f.particles < 1 || f.particles > 100000) os << "particles = " << f.particles << ": must be 1 to 100000";
  return os.str();
}

std::string validate(const BedOptions& o) {
  std::ostringstream os;
  const SettleOptions& s = o.settle;
  const PistonOptions& p = o.piston;
  if (!(s.gravity_factor >= 1.0 && s.gravity_factor <= 1000.0))
    os << "settle.gravity_factor = " << s.gravity_factor << ": must be in [1, 1000]";
  else if (!(s.local_damping >= 0.0 && s.local_damping < 1.0))
    os << "settle.local_damping = " << s.local_damping << ": must be in [0, 1)";
  else if (!(s.kinetic_per_mass > 0.0))
    os << "settle.kinetic_per_mass = " << s.kinetic_per_mass << ": must be positive (J/kg)";
  else if (!(s.min_time >= 0.0 && s.max_time >= s.min_time && std::isfinite(s.max_time)))
    os << "settle.max_time = " << s.max_time << ": must be finite and at least min_time = " << s.min_time;
  else if (s.candidates < 1 || s.candidates > 10000)
    os << "settle.candidates = " << s.candidates << ": must be 1 to 10000";
  else if (s.orientations < 1 || s.orientations > 1000)
    os << "settle.orientations = " << s.orientations << ": must be 1 to 1000";
  else if (!(p.speed > 0.0) || !std::isfinite(p.speed))
    os << "piston.speed = " << p.speed << ": must be a positive speed (m/s)";
  else if (!(p.target_value > 0.0) || !std::isfinite(p.target_value))
    os << "piston target = " << p.target_value << ": must be positive";
  else if (p.target == BedTarget::strain && !(p.target_value < 1.0))
    os << "piston.target_strain = " << p.target_value << ": must be below 1";
  else if (!(p.contact_threshold_N > 0.0))
    os << "piston.contact_threshold_N = " << p.contact_threshold_N << ": must be positive";
  else if (!(p.max_strain > 0.0 && p.max_strain < 1.0))
    os << "piston.max_strain = " << p.max_strain << ": must be in (0, 1)";
  else if (!(p.sample_spacing >= 0.0))
    os << "piston.sample_spacing = " << p.sample_spacing << ": must be non-negative (m)";
  else if (p.analysis_points < 1 || p.analysis_points > 10000)
    os << "piston.analysis_points = " << p.analysis_points << ": must be 1 to 10000";
  else if (!(p.start_clearance >= 0.0))
    os << "piston.start_clearance = " << p.start_clearance << ": must be non-negative (m)";
  else if (!(p.local_damping >= 0.0 && p.local_damping < 1.0))
    os << "piston.local_damping = " << p.local_damping << ": must be in [0, 1)";
  else if (!(o.dt_fraction > 0.0 && o.dt_fraction <= 1.0))
    os << "dt_fraction = " << o.dt_fraction << ": must be in (0, 1]";
  else if (!(o.mass_scale >= 1.0) || !std::isfinite(o.mass_scale))
    os << "mass_scale = " << o.mass_scale << ": must be at least 1";
  else if (!(o.skin_fraction > 0.0 && o.skin_fraction <= 2.0))
    os << "skin_fraction = " << o.skin_fraction << ": must be in (0, 2]";
  else if (o.threads < 1 || o.threads > 1024)
    os << "threads = " << o.threads << ": must be 1 to 1024";
  else if (!(o.t10_reference_m >= 0.0))
    os << "t10_reference = " << o.t10_reference_m << ": must be non-negative (m)";
  else if (!o.product_sieves_m.empty()) {
    SieveAnalysis s;
    s.sieve_m = o.product_sieves_m;
    s.retained_kg.assign(s.sieve_m.size() + 1, 0.0);
    if (std::string msg = s.validate(); !msg.empty()) os << "product " << msg;
  }
  return os.str();
}

std::vector<double> default_product_sieves(const SieveAnalysis& feed, double smallest_m) {
  std::vector<double> s = feed.sieve_m;
  while (!s.empty() && s.back() >= smallest_m && s.size() < 200) s.push_back(s.back() / std::numbers::sqrt2);
  return s;
}

CompressionResult compress_bed(engine::World& w, std::size_t piston, std::size_t floor, double area_m2,
                               const PistonOptions& o, double initial_top_m,
                               const std::function<std::uint32_t()>& broken_count,
                               const std::function<void(const BedSample&)>& analyse, std::size_t snapshot_count,
                               const std::function<void(std::size_t)>& snapshot,
                               const std::function<void(double)>& report) {
  CompressionResult res;
  engine::Wall& pw = w.walls[piston];
  // The piston starts from rest and reaches its speed over 20 steps (a finite acceleration).
  const double t0 = w.time, ramp = 20.0 * w.dt;
  engine::WallMotion m;
  m.kind = engine::WallMotion::Kind::velocity_program;
  m.times = {t0, t0 + ramp};
  m.values = {Vec3::Zero(), Vec3(0.0, 0.0, -o.speed)};
  pw.motion = m;
  const double work0 = pw.work;
  const double disp0 = pw.displacement.z();

  auto travel = [&]() { return -(w.walls[piston].displacement.z() - disp0); };
  auto gap = [&]() {
    return (w.walls[piston].origin.z() + w.walls[piston].displacement.z()) -
           (w.walls[floor].origin.z() + w.walls[floor].displacement.z());
  };
  const double spacing = o.sample_spacing > 0.0 ? o.sample_spacing : initial_top_m / 2000.0;
  const std::uint64_t every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(spacing / (o.speed * w.dt)));

  double travel0 = 0.0;
  auto make_sample = [&]() {
    BedSample s;
    s.time_s = w.time;
    s.travel_m = travel() - travel0;
    s.force_N = w.walls[piston].force.z();  // the bed pushes the piston up (+z)
    s.pressure_Pa = s.force_N / area_m2;
    s.strain = s.travel_m / res.height_m;
    s.work_J = w.walls[piston].work - work0;
    s.broken_bonds = broken_count ? broken_count() : 0u;
    return s;
  };
  auto progress_of = [&](const BedSample& s) {
    switch (o.target) {
      case BedTarget::force: return s.force_N / o.target_value;
      case BedTarget::pressure: return s.pressure_Pa / o.target_value;
      case BedTarget::strain: return s.strain / o.target_value;
    }
    return 0.0;
  };

  std::size_t next_point = 1, next_snapshot = 0;
  double progress = 0.0;
  std::uint64_t since = 0;
  for (;;) {
    const engine::StepStatus st = w.step();
    ++res.steps;
    if (!st.ok) {
      res.ok = false;
      res.stop_reason = "unstable: " + st.message;
      break;
    }
    if (!res.contact) {
      if (w.walls[piston].force.z() >= o.contact_threshold_N) {
        res.contact = true;
        res.height_m = gap();
        travel0 = travel();
        res.samples.push_back(make_sample());
        if (analyse) analyse(res.samples.back());
        since = 0;
      } else if (travel() > 0.5 * initial_top_m) {
        res.stop_reason = "no contact";
        break;
      }
      continue;
    }
    ++since;
    const BedSample s = make_sample();
    progress = std::max(progress, progress_of(s));
    const bool done = progress >= 1.0;
    const bool too_far = s.strain >= o.max_strain;
    // The last report is 100 %: the target is reached, or the max-strain stop ends the work.
    if (report && (res.steps % 64 == 0 || done || too_far)) report(done || too_far ? 1.0 : std::min(progress, 1.0));
    bool sampled = false;
    if (since >= every || done || too_far) {
      res.samples.push_back(s);
      sampled = true;
      since = 0;
    }
    const double n = static_cast<double>(o.analysis_points);
    if (next_point <= o.analysis_points && (progress >= static_cast<double>(next_point) / n || done || too_far)) {
      if (!sampled) res.samples.push_back(s);
      sampled = true;
      if (analyse) analyse(s);
      while (next_point <= o.analysis_points && progress >= static_cast<double>(next_point) / n) ++next_point;
      if (done || too_far) next_point = o.analysis_points + 1;
    }
    if (next_snapshot < snapshot_count &&
        progress >= static_cast<double>(next_snapshot + 1) / static_cast<double>(snapshot_count + 1)) {
      if (snapshot) snapshot(next_snapshot);
      ++next_snapshot;
    }
    if (done) {
      res.stop_reason = target_name(o.target);
      break;
    }
    if (too_far) {
      res.stop_reason = "max strain";
      break;
    }
  }
  return res;
}

namespace {

// Gravity at the earth's surface (m/s^2); the settle raises it by gravity_factor.
Vec3 earth_gravity() { return Vec3(0.0, 0.0, -9.81); }

// 1. Feed: particle k is template k mod T about its volume-weighted centre, turned by a uniform
// random rotation and scaled so that its equivalent diameter equals its drawn size.
struct FeedBodies {
  std::vector<DepositBody> bodies;
  std::vector<BedParticle> particles;
  double rmin = std::numeric_limits<double>::infinity(), rmax = 0.0;  // sphere radii (m)
};

FeedBodies shape_feed(const std::vector<ClusterTemplate>& templates, const std::vector<double>& sizes,
                      Rng& rng_rot) {
  std::vector<std::vector<Vec3>> centred(templates.size());
  std::vector<double> tdiam(templates.size()), factor(templates.size(), 1.0);
  for (std::size_t t = 0; t < templates.size(); ++t) {
    Vec3 c = Vec3::Zero();
    double wsum = 0.0;
    for (std::size_t i = 0; i < templates[t].size(); ++i) {
      const double wv = templates[t].radii[i] * templates[t].radii[i] * templates[t].radii[i];
      c += wv * templates[t].positions[i];
      wsum += wv;
    }
    c /= wsum;
    for (const Vec3& x : templates[t].positions) centred[t].push_back(x - c);
    tdiam[t] = equivalent_diameter(templates[t].radii);
    factor[t] = std::isfinite(templates[t].envelope_volume) ? templates[t].envelope_volume / templates[t].solid_volume() : 1.0;
  }
  FeedBodies fb;
  fb.bodies.resize(sizes.size());
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    const std::size_t t = k % templates.size();
    const double u1 = rng_rot.uniform01(), u2 = rng_rot.uniform01(), u3 = rng_rot.uniform01();
    const Eigen::Quaterniond q = uniform_rotation(u1, u2, u3);
    const double scale = sizes[k] / tdiam[t];
    DepositBody& body = fb.bodies[k];
    for (std::size_t i = 0; i < templates[t].size(); ++i) {
      body.x.push_back(q * (scale * centred[t][i]));
      body.r.push_back(scale * templates[t].radii[i]);
      fb.rmin = std::min(fb.rmin, body.r.back());
      fb.rmax = std::max(fb.rmax, body.r.back());
    }
    BedParticle bp;
    bp.template_index = t;
    bp.size_m = equivalent_diameter(body.r);
    bp.spheres = body.r.size();
    bp.mass_factor = factor[t];
    fb.particles.push_back(bp);
  }
  return fb;
}

// 2. Pour.
Deposit pour(const std::vector<DepositBody>& bodies, double die_r, const SettleOptions& settle, double rmin,
             Rng& rng_drop) {
  DepositionParams dp;
  dp.die_radius = die_r;
  dp.candidates = settle.candidates;
  dp.orientations = settle.orientations;
  dp.clearance = 1e-3 * rmin;  // nothing overlaps at t = 0
  return deposit_bodies(bodies, dp, rng_drop);
}

struct BedMaterials {
  std::uint32_t rock = 0, steel = 0;  // indices in the world's material table
  double rock_density = 0.0;          // mass-scaled (kg/m^3)
};

BedMaterials add_materials(engine::World& w, const SpbMaterial& mat, double mass_scale) {
  w.materials.clear();
  engine::Material rock = mat.rock, steel = mat.steel;
  rock.density *= mass_scale;
  BedMaterials bm;
  bm.rock = w.materials.add(rock, mat.rock_rock);
  bm.steel = w.materials.add(steel, mat.rock_steel);
  w.materials.set_interaction(bm.rock, bm.steel, mat.rock_steel);
  bm.rock_density = rock.density;
  return bm;
}

// Every sphere of the poured bed in the world frame, with the particle it belongs to.
struct PlacedSpheres {
  std::vector<Vec3> x;
  std::vector<double> r;
  std::vector<std::uint32_t> particle;
};

PlacedSpheres place_spheres(const std::vector<DepositBody>& bodies, const Deposit& dep) {
  PlacedSpheres ps;
  for (std::size_t k = 0; k < bodies.size(); ++k)
    for (std::size_t i = 0; i < bodies[k].x.size(); ++i) {
      ps.x.push_back(dep.offset[k] + dep.rotation[k] * bodies[k].x[i]);
      ps.r.push_back(bodies[k].r[i]);
      ps.particle.push_back(static_cast<std::uint32_t>(k));
    }
  return ps;
}

// A cache-friendly sphere order that keeps every rock's spheres contiguous: the rocks along the
// Morton curve of their centres, the spheres of each along the curve of theirs. Rocks whose
// spheres are contiguous have bonds that touch disjoint index ranges, so the bond stage can
// hand whole rocks to threads and add their loads directly (parallel_bond.hpp).
std::vector<std::uint32_t> rock_contiguous_order(const std::vector<DepositBody>& bodies,
                                                 const std::vector<Vec3>& rock_centres,
                                                 const std::vector<Vec3>& all_x, double rmax) {
  std::vector<std::uint32_t> order;
  order.reserve(all_x.size());
  std::vector<std::size_t> first(bodies.size() + 1, 0);
  for (std::size_t k = 0; k < bodies.size(); ++k) first[k + 1] = first[k] + bodies[k].x.size();
  const auto rock_order = engine::morton_order(rock_centres, 2.0 * rmax);
  for (std::uint32_t k : rock_order) {
    const std::vector<Vec3> xk(all_x.begin() + static_cast<long>(first[k]), all_x.begin() + static_cast<long>(first[k + 1]));
    for (std::uint32_t q : engine::morton_order(xk, 2.0 * rmax))
      order.push_back(static_cast<std::uint32_t>(first[k] + q));
  }
  return order;
}

// Adds the spheres in `order` and returns the particle of each world sphere; each sphere's
// unscaled mass times its particle's mass_factor (its share of the rock's) goes to its particle
// and to the bed.
std::vector<std::uint32_t> add_spheres(engine::World& w, const PlacedSpheres& ps, const std::vector<std::uint32_t>& order,
                                       const BedMaterials& bm, double mass_scale,
                                       std::vector<BedParticle>& particles, double& bed_mass_kg) {
  std::vector<std::uint32_t> inst;
  inst.reserve(order.size());
  for (std::uint32_t k : order) {
    w.spheres.add(ps.x[k], ps.r[k], bm.rock_density, bm.rock, k);
    inst.push_back(ps.particle[k]);
    const double mk = w.spheres.mass.back() / mass_scale * particles[ps.particle[k]].mass_factor;
    particles[ps.particle[k]].mass_kg += mk;
    bed_mass_kg += mk;
  }
  return inst;
}

void set_settle_params(engine::WorldParams& params, const BedOptions& o, double rmin) {
  params.gravity = o.settle.gravity_factor * earth_gravity();
  params.dt = 0.0;
  params.dt_fraction = o.dt_fraction;
  params.threads = o.threads;
  params.skin = o.skin_fraction * rmin;
}

// The floor (wall 0), the piston (wall 1) and, when confined, the die.
void add_walls(engine::World& w, const BedGeometry& g, double deposit_top, std::uint32_t mat_steel) {
  const double die_r = 0.5 * g.die_diameter;
  engine::Wall floor = engine::Wall::infinite_plane(Vec3::Zero(), Vec3::UnitZ());
  floor.name = "floor";
  floor.material = mat_steel;
  // The piston waits well above the deposit until settling is over.
  engine::Wall piston = engine::Wall::infinite_plane(Vec3(0.0, 0.0, deposit_top + g.die_diameter), -Vec3::UnitZ());
  piston.name = "piston";
  piston.material = mat_steel;
  w.walls.push_back(floor);
  w.walls.push_back(piston);
  if (g.confined) {
    engine::Wall die = engine::Wall::cylinder_inner(Vec3::Zero(), Vec3::UnitZ(), die_r,
                                                    deposit_top + 2.0 * g.die_diameter, false, false);
    die.name = "die";
    die.material = mat_steel;
    w.walls.push_back(die);
  }
}

void finish(BedResult& res, const engine::World& w, const std::string& reason, bool ok) {
  res.ok = ok;
  res.stop_reason = reason;
  for (const auto& stg : w.stages) res.stage_seconds.emplace_back(stg.name, stg.seconds);
}

BedSnapshot snapshot_of(const engine::World& w, const engine::Bonds& bonds, const std::string& label) {
  BedSnapshot s;
  s.label = label;
  s.time_s = w.time;
  s.x = w.spheres.x;
  s.fragments = engine::analyse_fragments(w.spheres, bonds);
  s.bonds.i = bonds.i;
  s.bonds.j = bonds.j;
  s.bonds.intact = bonds.intact;
  s.bonds.sigma = bonds.sigma;
  return s;
}

// 3. Settle: until the kinetic energy per (scaled) mass is low after min_time, or max_time.
// Returns the steps taken, and the engine's message when it went unstable.
struct SettleRun {
  std::uint64_t steps = 0;
  bool ok = true;
  std::string message;
};

SettleRun settle(engine::World& w, const SettleOptions& o, const std::function<void(const char*, double)>& progress) {
  SettleRun run;
  const std::uint64_t check_every = 100;
  double scaled_mass = 0.0;
  for (double mk : w.spheres.mass) scaled_mass += mk;
  for (;;) {
    const engine::StepStatus st = w.advance(check_every);
    run.steps += check_every;
    if (!st.ok) {
      run.ok = false;
      run.message = st.message;
      return run;
    }
    if (progress) progress("settle", 0.5 * std::min(1.0, w.time / o.max_time));
    const double ke = (w.energy.kinetic + w.energy.rotational) / scaled_mass;
    if ((w.time >= o.min_time && ke < o.kinetic_per_mass) || w.time >= o.max_time) break;
  }
  return run;
}

// After settling: earth's gravity, the piston's damping, and the highest sphere surface (m).
double end_settle(engine::World& w, double piston_damping) {
  w.params.gravity = earth_gravity();
  remove_stage(w, "local_damping");
  if (piston_damping > 0.0) engine::install_local_damping(w, piston_damping);
  double top = 0.0;
  for (std::size_t k = 0; k < w.spheres.size(); ++k) top = std::max(top, w.spheres.x[k].z() + w.spheres.radius[k]);
  return top;
}

// What the t10 analysis and the product measure against.
struct ProductMeasure {
  double ref = 0.0;             // t10 reference size (m)
  std::vector<double> sieves;   // product sieves (m)
  double bed_mass = 0.0;        // unscaled rock mass (kg)
  std::vector<double> to_rock;  // per world sphere: its particle's mass_factor / mass_scale (-)
};

// The fragments with their masses as the lab would weigh them: unscaled, and of the rock their
// spheres stand for (BedParticle::mass_factor). Bonds join spheres of one particle only, so a
// fragment's first sphere names its particle.
engine::FragmentAnalysis rock_fragments(const engine::World& w, const engine::Bonds& bonds, const ProductMeasure& pm) {
  engine::FragmentAnalysis fa = engine::analyse_fragments(w.spheres, bonds);
  fa.total_mass = 0.0;
  double largest = 0.0;
  for (engine::Fragment& f : fa.fragments) {
    f.mass *= pm.to_rock[f.first_sphere];
    fa.total_mass += f.mass;
    largest = std::max(largest, f.mass);
  }
  fa.largest_mass_fraction = fa.total_mass > 0.0 ? largest / fa.total_mass : 0.0;
  return fa;
}

// One point of the t10 curve: the fragments now, against the specific energy so far.
BedEnergyPoint energy_point(const engine::World& w, const engine::Bonds& bonds, const BedSample& s,
                            const ProductMeasure& pm) {
  const engine::FragmentAnalysis fa = rock_fragments(w, bonds, pm);
  BedEnergyPoint p;
  p.strain = s.strain;
  p.force_N = s.force_N;
  p.specific_energy_J_kg = s.work_J / pm.bed_mass;
  p.t10_percent = fa.t10(pm.ref);
  p.t10_sieved_percent = sieve_fragments(fa, pm.sieves).passing_at(pm.ref / 10.0);
  p.largest_mass_fraction = fa.largest_mass_fraction;
  p.fragments = fa.fragments.size();
  p.broken_bonds = s.broken_bonds;
  return p;
}

// 4. Compress: the piston is put just above the highest sphere (wall 1 over floor wall 0).
CompressionResult compress(engine::World& w, const engine::Bonds& bonds, const PistonOptions& p, double die_area_m2,
                           double top, double rmin, std::size_t snapshots, const ProductMeasure& pm,
                           std::vector<BedEnergyPoint>& t10_curve, std::vector<BedSnapshot>& kept,
                           const std::function<void(const char*, double)>& progress) {
  w.walls[1].origin.z() = top + (p.start_clearance > 0.0 ? p.start_clearance : 0.1 * rmin);
  w.rebuild_requested = true;
  const std::size_t between = snapshots > 2 ? snapshots - 2 : 0;
  return compress_bed(
      w, 1, 0, die_area_m2, p, top, [&bonds]() { return static_cast<std::uint32_t>(bonds.broken_count()); },
      [&](const BedSample& s) { t10_curve.push_back(energy_point(w, bonds, s, pm)); },
      between, [&](std::size_t k) { kept.push_back(snapshot_of(w, bonds, "step-" + std::to_string(k + 1))); },
      [&progress](double f) {
        if (progress) progress("compress", 0.5 + 0.5 * f);
      });
}

// 5. Product: the final fragments (unscaled masses), their t10 and sieve table, the feed's.
struct BedProduct {
  engine::FragmentAnalysis fragments;
  double t10_percent = 0.0;
  SieveAnalysis product, feed;
};

BedProduct measure_product(const engine::World& w, const engine::Bonds& bonds, const ProductMeasure& pm,
                           const std::vector<BedParticle>& particles) {
  BedProduct out;
  out.fragments = rock_fragments(w, bonds, pm);
  out.t10_percent = out.fragments.t10(pm.ref);
  out.product = sieve_fragments(out.fragments, pm.sieves);
  std::vector<double> fd, fm;
  for (const BedParticle& p : particles) {
    fd.push_back(p.size_m);
    fm.push_back(p.mass_kg);
  }
  out.feed = sieve_sizes(fd, fm, pm.sieves);
  return out;
}

}  // namespace

BedResult run_bed_test(const std::vector<ClusterTemplate>& templates, const SpbMaterial& mat, const BedGeometry& g,
                       const BedFeed& feed, const BedOptions& o) {
  BedResult res;
  res.mass_scale = o.mass_scale;
  const double die_r = 0.5 * g.die_diameter;
  res.die_area_m2 = std::numbers::pi * die_r * die_r;

  Rng rng_sizes(mix(feed.seed, 1)), rng_rot(mix(feed.seed, 2)), rng_drop(mix(feed.seed, 3));
  const std::vector<double> sizes = draw_feed_sizes(feed_classes(feed.sieves), feed.particles, rng_sizes);
  FeedBodies fb = shape_feed(templates, sizes, rng_rot);
  res.particles = std::move(fb.particles);
  const double rmin = fb.rmin, rmax = fb.rmax;
  const Deposit dep = pour(fb.bodies, die_r, o.settle, rmin, rng_drop);
  if (!dep.error.empty()) {
    res.ok = false;
    res.stop_reason = "deposition: " + dep.error;
    return res;
  }
  res.deposit_top_m = dep.top_z;

  engine::World w;
  const BedMaterials bm = add_materials(w, mat, o.mass_scale);
  const PlacedSpheres ps = place_spheres(fb.bodies, dep);
  const std::vector<std::uint32_t> order = rock_contiguous_order(fb.bodies, dep.offset, ps.x, rmax);
  const std::vector<std::uint32_t> inst = add_spheres(w, ps, order, bm, o.mass_scale, res.particles, res.bed_mass_kg);
  res.spheres = w.spheres.size();
  res.radii = w.spheres.radius;
  for (double rk : res.radii) res.solid_volume_m3 += 4.0 / 3.0 * std::numbers::pi * rk * rk * rk;
  set_settle_params(w.params, o, rmin);
  add_walls(w, g, dep.top_z, bm.steel);

  // Bonds inside each particle only.
  engine::BondFormationParams formation = mat.formation;
  formation.seed = mix(feed.seed, 4);
  auto model = engine::install_bonds(w, formation, mat.bond,
                                     [&inst](std::uint32_t a, std::uint32_t b) { return inst[a] == inst[b]; });
  const engine::Bonds& bonds = model->bonds;
  res.bonds = bonds.size();
  if (o.settle.local_damping > 0.0) engine::install_local_damping(w, o.settle.local_damping);
  const engine::StepStatus init = w.initialise();
  res.dt = w.dt;
  if (!init.ok) {
    finish(res, w, "unstable: " + init.message, false);
    return res;
  }

  const SettleRun sr = settle(w, o.settle, o.progress);
  res.settle_steps += sr.steps;
  if (!sr.ok) {
    finish(res, w, "unstable while settling: " + sr.message, false);
    return res;
  }
  res.settle_time_s = w.time;
  res.settle_broken_bonds = static_cast<std::uint32_t>(bonds.broken_count());
  const double top = end_settle(w, o.piston.local_damping);
  res.settled_top_m = top;
  if (o.snapshots >= 2) res.snapshots.push_back(snapshot_of(w, bonds, "settled"));

  ProductMeasure pm;
  pm.ref = o.t10_reference_m > 0.0 ? o.t10_reference_m : feed_reference_size(feed.sieves);
  res.t10_reference_m = pm.ref;
  pm.bed_mass = res.bed_mass_kg;
  pm.to_rock.resize(inst.size());
  for (std::size_t k = 0; k < inst.size(); ++k) pm.to_rock[k] = res.particles[inst[k]].mass_factor / o.mass_scale;
  pm.sieves = o.product_sieves_m.empty() ? default_product_sieves(feed.sieves, 2.0 * rmin) : o.product_sieves_m;
  const CompressionResult cr =
      compress(w, bonds, o.piston, res.die_area_m2, top, rmin, o.snapshots, pm, res.t10_curve, res.snapshots, o.progress);
  res.samples = cr.samples;
  res.bed_height_m = cr.height_m;
  if (cr.height_m > 0.0) res.bed_solid_fraction = res.solid_volume_m3 / (res.die_area_m2 * cr.height_m);
  res.compress_steps = cr.steps;
  if (!res.samples.empty()) res.specific_energy_J_kg = res.samples.back().work_J / pm.bed_mass;

  BedProduct bp = measure_product(w, bonds, pm, res.particles);
  res.fragments = std::move(bp.fragments);
  res.t10_percent = bp.t10_percent;
  res.product = std::move(bp.product);
  res.feed = std::move(bp.feed);
  res.broken_bonds = bonds.broken_count();
  res.breaks = bonds.breaks;
  if (o.snapshots >= 1) res.snapshots.push_back(snapshot_of(w, bonds, "final"));
  finish(res, w, cr.stop_reason, cr.ok && cr.contact);
  return res;
}

}  // namespace bpmcal::calib
