#pragma once
// One single particle breakage (SPB) test and a data set of them: the record type shared by the
// lab importer and the virtual SPB test (DESIGN.md: "a virtual test produces the same record
// type as the lab rig"). Plain data, SI units inside; files use g and mm (see data/README.md).
//
// Displacement is the travel of the moving plate since the start of the log, positive in
// compression. The rock's height is the plate gap at the contact threshold (thesis 5.1: LabVIEW
// registers the gap at 50 N); a record may state it, or state the gap at the start of the log
// (gap0_m) from which the detected contact gives it.
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace bpmcal::calib {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct SpbRecord {
  std::string id;                 // unique within a data set; also the record file's stem
  double mass_kg = kNaN;          // weighed before the test; NaN when not weighed
  double height_m = kNaN;         // plate gap at the contact threshold; NaN: detect from gap0_m
  double gap0_m = kNaN;           // plate gap at the first sample; NaN when unknown
  double critical_force_N = kNaN; // stated by the source (a lab reading or the generator's
                                  // truth); NaN when not stated. Detection from the curve wins;
                                  // a stated value is cross-checked against it.
  bool broken = true;             // stated outcome; false: unbroken at the compression limit
  std::string mode;               // stated breakage mode ("single", "sequential", "unbroken") or ""
  std::string notes;
  // The curve, one entry per sample, equal lengths.
  std::vector<double> time_s;
  std::vector<double> displacement_m;
  std::vector<double> force_N;

  std::size_t size() const { return force_N.size(); }
};

// Where a record came from, for messages "file:line:column". Parallel to Dataset::records; empty
// strings/zeros for records made in memory (the virtual test, the generator).
struct RecordSource {
  std::string index_file;               // file holding the record's summary row
  long index_line = 0;                  // its line
  std::string curve_file;               // file holding the samples
  std::vector<long> sample_lines;       // line of each sample in curve_file
  int time_column = 0, displacement_column = 0, force_column = 0;  // 1-based; 0 unknown
};

// dataset.toml (see data/README.md for the file form).
struct DatasetInfo {
  std::string name;
  std::string description;
  bool synthetic = false;
  std::string rock;                     // rock description
  double density_kg_m3 = kNaN;          // solid density, for the mass check
  std::string provenance;
  std::string rig;                      // rig description
  double contact_threshold_N = 50.0;    // thesis 5.1: height taken at 50 N
  double compression_limit = 0.10;      // thesis 5.1: compressed 10 % (of the height)
  double sample_rate_Hz = kNaN;
  std::string notes;
  // Free key = text pairs of the [generator] table (synthetic sets list every choice there),
  // kept sorted by key so that writing is canonical.
  std::vector<std::pair<std::string, std::string>> generator;
};

struct Dataset {
  DatasetInfo info;
  std::vector<SpbRecord> records;
  std::vector<RecordSource> sources;  // same length as records, or empty
};

}  // namespace bpmcal::calib
