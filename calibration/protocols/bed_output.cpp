#include "calibration/protocols/bed_output.hpp"

#include <cmath>

#include "calibration/util/atomic_file.hpp"
#include "calibration/util/csv_table.hpp"
#include "calibration/util/json_writer.hpp"
#include "calibration/util/number_text.hpp"
#include "calibration/protocols/paraview_output.hpp"

namespace bpmcal::calib {

namespace fs = std::filesystem;

namespace {
std::string n(double v) { return format_number(v); }
const char* target_key(BedTarget t) {
  return t == BedTarget::force ? "target_force_N" : t == BedTarget::pressure ? "target_pressure_Pa" : "target_strain";
}
}  // namespace

BedRecord bed_record(const BedResult& r, const std::string& id) {
  BedRecord rec;
  rec.id = id;
  rec.mass_kg = r.bed_mass_kg;
  rec.bed_height_m = r.bed_height_m;
  rec.die_diameter_m = std::sqrt(4.0 * r.die_area_m2 / 3.14159265358979323846);
  rec.t10_reference_m = r.t10_reference_m;
  rec.notes = "simulated: " + r.stop_reason;
  const double t0 = r.samples.empty() ? 0.0 : r.samples.front().time_s;
  for (const BedSample& s : r.samples) {
    rec.time_s.push_back(s.time_s - t0);
    rec.displacement_m.push_back(s.travel_m);
    rec.force_N.push_back(s.force_N);
  }
  rec.has_product = true;
  rec.product = r.product;
  rec.has_feed = true;
  rec.feed = r.feed;
  return rec;
}

BedDataset bed_dataset_of(const BedSpec& spec, const BedResult& r) {
  BedDataset ds;
  ds.info.name = spec.name;
  ds.info.description = "virtual bed test by bpmcal bed (" + std::to_string(r.particles.size()) + " meta-particles, " +
                        std::to_string(r.spheres) + " spheres)";
  ds.info.provenance = "bpmcal bed " + spec.file;
  ds.info.synthetic = true;
  ds.info.rock_description = spec.material.rock.name;
  ds.info.density_kg_m3 = spec.material.rock.density;
  ds.info.die_diameter_m = spec.geometry.die_diameter;
  ds.info.confined = spec.geometry.confined;
  ds.records.push_back(bed_record(r));
  return ds;
}

std::string bed_series_csv(const BedResult& r) {
  std::string o = "time_s,travel_mm,force_N,pressure_MPa,strain,work_J,specific_energy_J_kg,broken_bonds\n";
  for (const BedSample& s : r.samples)
    o += n(s.time_s) + ',' + n(1e3 * s.travel_m) + ',' + n(s.force_N) + ',' + n(1e-6 * s.pressure_Pa) + ',' + n(s.strain) +
         ',' + n(s.work_J) + ',' + n(s.work_J / r.bed_mass_kg) + ',' + std::to_string(s.broken_bonds) + '\n';
  return o;
}

std::string bed_t10_csv(const BedResult& r) {
  std::string o =
      "specific_energy_J_kg,t10_percent,strain,force_N,broken_bonds,fragments,largest_mass_fraction,t10_sieved_percent\n";
  for (const BedEnergyPoint& p : r.t10_curve)
    o += n(p.specific_energy_J_kg) + ',' + n(p.t10_percent) + ',' + n(p.strain) + ',' + n(p.force_N) + ',' +
         std::to_string(p.broken_bonds) + ',' + std::to_string(p.fragments) + ',' + n(p.largest_mass_fraction) + ',' +
         n(p.t10_sieved_percent) + '\n';
  return o;
}

std::string sieve_table_csv(const SieveAnalysis& s) {
  std::string o = "sieve_mm,retained_g,retained_percent,passing_percent\n";
  const auto ret = s.retained_percent();
  const auto pass = s.passing_percent();
  for (std::size_t k = 0; k < s.sieve_m.size(); ++k)
    o += n(1e3 * s.sieve_m[k]) + ',' + n(1e3 * s.retained_kg[k]) + ',' + n(ret[k]) + ',' + n(pass[k]) + '\n';
  o += "0," + n(1e3 * s.retained_kg.back()) + ',' + n(ret.back()) + ",0\n";
  return o;
}

std::string bed_summary_json(const BedSpec& spec, const BedResult& r) {
  JsonWriter j;
  j.begin_object();
  j.member("format", "bpmcal bed summary 1");
  j.member("name", spec.name);
  j.key("configuration").begin_object();
  j.member("spec", spec.file);
  j.member("material_file", spec.material_file);
  j.member("die_diameter_m", spec.geometry.die_diameter);
  j.member("confined", spec.geometry.confined);
  j.member("particles", static_cast<int>(spec.feed.particles));
  j.member("seed", std::to_string(spec.feed.seed));
  j.key("templates").begin_array();
  for (const auto& t : spec.templates) j.value(t.name);
  j.end_array();
  const BedOptions& o = spec.options;
  j.member("settle_gravity_factor", o.settle.gravity_factor);
  j.member("settle_local_damping", o.settle.local_damping);
  j.member("settle_kinetic_per_mass_J_kg", o.settle.kinetic_per_mass);
  j.member("settle_min_time_s", o.settle.min_time);
  j.member("settle_max_time_s", o.settle.max_time);
  j.member("drop_candidates", o.settle.candidates);
  j.member("drop_orientations", o.settle.orientations);
  j.member("piston_speed_m_s", o.piston.speed);
  j.member(target_key(o.piston.target), o.piston.target_value);
  j.member("contact_threshold_N", o.piston.contact_threshold_N);
  j.member("max_strain", o.piston.max_strain);
  j.member("piston_local_damping", o.piston.local_damping);
  j.member("dt_fraction", o.dt_fraction);
  j.member("mass_scale", o.mass_scale);
  j.member("skin_fraction", o.skin_fraction);
  j.member("bond_kn_N_m3", spec.material.bond.kn);
  j.member("bond_ks_N_m3", spec.material.bond.ks);
  j.member("bond_contact_factor", spec.material.formation.contact_factor);
  j.end_object();
  j.key("result").begin_object();
  j.member("ok", r.ok);
  j.member("stop_reason", r.stop_reason);
  j.member("spheres", static_cast<int>(r.spheres));
  j.member("bonds", static_cast<int>(r.bonds));
  j.member("broken_bonds", static_cast<int>(r.broken_bonds));
  j.member("settle_broken_bonds", static_cast<int>(r.settle_broken_bonds));
  j.member("dt_s", r.dt);
  j.member("settle_steps", std::to_string(r.settle_steps));
  j.member("compress_steps", std::to_string(r.compress_steps));
  j.member("settle_time_s", r.settle_time_s);
  j.member("bed_mass_kg", r.bed_mass_kg);
  j.member("deposit_top_m", r.deposit_top_m);
  j.member("settled_top_m", r.settled_top_m);
  j.member("bed_height_m", r.bed_height_m);
  j.member("die_area_m2", r.die_area_m2);
  j.member("solid_volume_m3", r.solid_volume_m3);
  j.member("bed_solid_fraction", r.bed_solid_fraction);
  if (!r.samples.empty()) {
    const BedSample& s = r.samples.back();
    j.member("final_force_N", s.force_N);
    j.member("final_pressure_Pa", s.pressure_Pa);
    j.member("final_strain", s.strain);
    j.member("piston_work_J", s.work_J);
  }
  j.member("specific_energy_J_kg", r.specific_energy_J_kg);
  j.member("t10_reference_m", r.t10_reference_m);
  j.member("t10_percent", r.t10_percent);
  j.member("fragments", static_cast<int>(r.fragments.fragments.size()));
  j.member("largest_mass_fraction", r.fragments.largest_mass_fraction);
  j.key("product_passing_percent").begin_array();
  const auto pass = r.product.passing_percent();
  for (std::size_t k = 0; k < pass.size(); ++k) {
    j.begin_object();
    j.member("sieve_m", r.product.sieve_m[k]);
    j.member("passing_percent", pass[k]);
    j.end_object();
  }
  j.end_array();
  j.end_object();
  j.end_object();
  return j.str();
}

void write_bed_output(const BedSpec& spec, const BedResult& r, const fs::path& dir) {
  write_bed_dataset(bed_dataset_of(spec, r), dir);
  io::write_file_atomic(dir / "series.csv", bed_series_csv(r));
  io::write_file_atomic(dir / "t10_energy.csv", bed_t10_csv(r));
  io::write_file_atomic(dir / "product_table.csv", sieve_table_csv(r.product));
  io::write_file_atomic(dir / "feed_table.csv", sieve_table_csv(r.feed));
  std::string b = "time_s,mode,x_mm,y_mm,z_mm,sigma_MPa,tau_MPa\n";
  for (const auto& e : r.breaks)
    b += n(e.time) + ',' + (e.mode == engine::BreakMode::tension ? "tension" : "shear") + ',' + n(1e3 * e.position.x()) +
         ',' + n(1e3 * e.position.y()) + ',' + n(1e3 * e.position.z()) + ',' + n(1e-6 * e.sigma) + ',' + n(1e-6 * e.tau) +
         '\n';
  io::write_file_atomic(dir / "bond_breaks.csv", b);
  std::string p = "particle,template,size_mm,mass_g,spheres\n";
  for (std::size_t k = 0; k < r.particles.size(); ++k) {
    const BedParticle& q = r.particles[k];
    p += std::to_string(k + 1) + ',' + csv_cell(spec.templates[q.template_index].name) + ',' + n(1e3 * q.size_m) + ',' +
         n(1e3 * q.mass_kg) + ',' + std::to_string(q.spheres) + '\n';
  }
  io::write_file_atomic(dir / "particles.csv", p);
  io::write_file_atomic(dir / "summary.json", bed_summary_json(spec, r));
  io::write_file_atomic(dir / "spec.toml", spec.source_text);
  if (!r.snapshots.empty()) {
    fs::create_directories(dir / "vtk");
    for (const BedSnapshot& s : r.snapshots) {
      SpbResult view;  // the SPB writer's input: state, radii, fragment labels, bonds
      view.final_x = s.x;
      view.final_r = r.radii;
      view.fragments = s.fragments;
      view.final_bonds = s.bonds;
      write_paraview(view, dir / "vtk" / s.label);
    }
  }
}

}  // namespace bpmcal::calib
