#pragma once
// Lab bed-test (piston-and-die) data: measured piston force-displacement records and product
// sieve analyses, in the same spirit as the SPB data set (calibration/labdata): a folder of
// CSV files with units in every header, described by a TOML file, read with file:line:column
// messages, checked with every problem listed at once. `bpmcal bed` writes its simulated test
// in exactly this layout, so measured and simulated beds go through one reader and one check.
//
//   bedtests.toml        name, description, provenance, synthetic, notes,
//                        [rock] description, density_kg_m3; [die] diameter_mm, confined
//   index.csv            id,mass_g,bed_height_mm,die_diameter_mm,t10_reference_mm,notes
//                        (id required; mass_kg, *_m accepted; empty cell = not known;
//                        die_diameter empty: [die] diameter_mm)
//   curves/<id>.csv      time_s,displacement_mm,force_N (time_ms, displacement_m|um, force_kN
//                        accepted): piston travel since the bed height was taken (the preload),
//                        positive into the bed, and the piston force
//   products/<id>.csv    sieve_mm,retained_g (retained_kg accepted): one row per sieve, apertures
//                        strictly descending, the last row the pan with sieve_mm = 0
//   feeds/<id>.csv       the feed's sieve analysis, same columns (optional)
// A record needs a curve or a product (or both). The full description: data/bed/README.md.
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "calibration/labdata/sieve_analysis.hpp"
#include "calibration/labdata/dataset_checks.hpp"

namespace bpmcal::calib {

struct BedDatasetInfo {
  std::string name, description, provenance, notes;
  bool synthetic = false;
  std::string rock_description;
  double density_kg_m3 = std::numeric_limits<double>::quiet_NaN();
  double die_diameter_m = std::numeric_limits<double>::quiet_NaN();  // default for the records
  bool confined = true;
};

struct BedRecord {
  std::string id;
  double mass_kg = std::numeric_limits<double>::quiet_NaN();          // bed mass
  double bed_height_m = std::numeric_limits<double>::quiet_NaN();     // at the preload
  double die_diameter_m = std::numeric_limits<double>::quiet_NaN();
  double t10_reference_m = std::numeric_limits<double>::quiet_NaN();  // original size for t10
  std::string notes;
  std::vector<double> time_s, displacement_m, force_N;  // the curve (may be empty)
  bool has_product = false, has_feed = false;
  SieveAnalysis product, feed;
};

// Where each value came from, for messages.
struct BedRecordSource {
  std::string index_file;
  long index_line = 0;
  std::string curve_file, product_file, feed_file;
  std::vector<long> curve_lines, product_lines, feed_lines;
  int time_column = 0, displacement_column = 0, force_column = 0;
};

struct BedDataset {
  BedDatasetInfo info;
  std::vector<BedRecord> records;
  std::vector<BedRecordSource> sources;  // parallel to records when read from files
};

// Syntax (numbers, columns, keys, files, the pan row) throws InputError "file:line: key: ...".
BedDataset read_bed_dataset(const std::filesystem::path& dir);
BedDatasetInfo parse_bedtests_toml(const std::string& text, const std::string& file);
std::string bedtests_toml_text(const BedDatasetInfo& info);
std::string bed_index_csv_text(const BedDataset& ds);
std::string bed_curve_csv_text(const BedRecord& r);
std::string sieve_csv_text(const SieveAnalysis& s);
// Writes the folder into `dir` (an existing, empty folder: a StagingDir's path). Numbers with
// 15 significant digits (number_text.hpp): read -> write is byte-identical.
void write_bed_dataset(const BedDataset& ds, const std::filesystem::path& dir);

// What a record says, derived the same way for lab and simulation.
struct BedRecordSummary {
  std::string id;
  bool usable = false;
  double max_force_N = std::numeric_limits<double>::quiet_NaN();
  double max_pressure_Pa = std::numeric_limits<double>::quiet_NaN();     // needs the die diameter
  double max_strain = std::numeric_limits<double>::quiet_NaN();          // needs the bed height
  double work_J = std::numeric_limits<double>::quiet_NaN();              // trapezoid of F dx
  double specific_energy_J_kg = std::numeric_limits<double>::quiet_NaN();  // needs the mass
  double t10_reference_m = std::numeric_limits<double>::quiet_NaN();     // stated, else from the feed
  double t10_percent = std::numeric_limits<double>::quiet_NaN();         // from the product curve
  double product_mass_kg = std::numeric_limits<double>::quiet_NaN();
};

struct BedCheckOptions {
  double displacement_noise_m = 0.02e-3;  // backwards travel tolerated (m)
  double mass_balance_rel = 0.02;         // product / feed mass vs bed mass (-)
  double force_noise_N = 50.0;            // negative force tolerated (N)
};

struct BedDatasetAnalysis {
  std::vector<BedRecordSummary> records;
  std::vector<Problem> problems;  // labdata's Problem: severity, record, where, key, message
  int errors = 0, warnings = 0, notes = 0;
};

// Every content check, each problem with its place (see data/bed/README.md for the list).
BedDatasetAnalysis analyse_bed_dataset(const BedDataset& ds, const BedCheckOptions& o = {});

}  // namespace bpmcal::calib
