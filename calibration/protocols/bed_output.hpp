#pragma once
// The output folder of `bpmcal bed` (data/bed/README.md, "Output"). It is a bed data set in the
// lab layout (bed_dataset.hpp: bedtests.toml, index.csv, curves/sim.csv, products/sim.csv,
// feeds/sim.csv), so `bpmcal bed --check OUT` and every comparison read the simulation exactly
// as a measured test, plus the simulation's own tables:
//   series.csv        time_s,travel_mm,force_N,pressure_MPa,strain,work_J,specific_energy_J_kg,broken_bonds
//   t10_energy.csv    specific_energy_J_kg,t10_percent,strain,force_N,broken_bonds,fragments,largest_mass_fraction,
//                     t10_sieved_percent (t10 read from the fragments sieved on the product sieves)
//   product_table.csv, feed_table.csv   sieve_mm,retained_g,retained_percent,passing_percent (pan: sieve 0)
//   bond_breaks.csv   time_s,mode,x_mm,y_mm,z_mm,sigma_MPa,tau_MPa (every break, settling included)
//   particles.csv     particle,template,size_mm,mass_g,spheres
//   summary.json      configuration and results (format "bpmcal bed summary 1")
//   spec.toml         the spec as read
//   vtk/<label>_spheres.vtk, vtk/<label>_bonds.vtk   ParaView snapshots ([output] snapshots)
// Timings are printed, never written, so the folder is bit-identical for a given spec.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "calibration/labdata/bed_dataset.hpp"
#include "calibration/protocols/bed_spec.hpp"

namespace bpmcal::calib {

// The simulated test as a lab record (id "sim"): curve from the contact sample on, time and
// travel since then; product and feed sieve analyses.
BedRecord bed_record(const BedResult& r, const std::string& id = "sim");
BedDataset bed_dataset_of(const BedSpec& spec, const BedResult& r);

std::string bed_series_csv(const BedResult& r);
std::string bed_t10_csv(const BedResult& r);
std::string sieve_table_csv(const SieveAnalysis& s);
nlohmann::ordered_json bed_summary_json(const BedSpec& spec, const BedResult& r);

// Writes everything into `dir` (an existing, empty folder: a StagingDir's path).
void write_bed_output(const BedSpec& spec, const BedResult& r, const std::filesystem::path& dir);

}  // namespace bpmcal::calib
