#pragma once
// The data set folder (data/README.md):
//   dataset.toml        name, rock, density, provenance, rig, threshold, limit, rate, units, notes
//   index.csv           id,mass_g,height_mm,gap0_mm,critical_force_N,broken,mode,notes
//   records/<id>.csv    time_s,displacement_mm,force_N
// Units are read from the headers (mass_g or mass_kg, force_N or force_kN, ...); files we write
// use g, mm, N, s with canonical number text (number_text.hpp), so read -> write is byte-stable.
#include <filesystem>
#include <string>

#include "calibration/util/csv_table.hpp"
#include "calibration/labdata/spb_record.hpp"

namespace bpmcal::calib {

// Reads and validates the syntax (numbers, columns, files present). Content problems (NaN,
// duplicated ids, ...) are left to check_dataset so that they are all listed at once.
Dataset read_dataset_folder(const std::filesystem::path& dir);

// Writes the three parts into `dir` (an existing, empty folder: a StagingDir's path).
void write_dataset_folder(const Dataset& ds, const std::filesystem::path& dir);

DatasetInfo parse_dataset_toml(const std::string& text, const std::string& file);
std::string dataset_toml_text(const DatasetInfo& info);

// One record's curve as CSV text (time_s,displacement_mm,force_N) and back.
std::string record_csv_text(const SpbRecord& r);
// Fills r's curve from a table; src gets the sample lines and columns.
void read_record_curve(const CsvTable& t, SpbRecord& r, RecordSource& src, bool decimal_comma = false);

std::string index_csv_text(const Dataset& ds);

// index.csv alone: records without curves, with their rows' places.
struct IndexTable {
  std::vector<SpbRecord> records;
  std::vector<RecordSource> sources;
};
IndexTable read_index_csv(const std::string& path);

// A cell as a number with the message "file:line: column C (name): expected a number".
double cell_number(const CsvTable& t, const CsvRow& row, int col, bool allow_empty, bool decimal_comma = false);
bool parse_bool_cell(const CsvTable& t, const CsvRow& row, int col, bool empty_value);

// A record id must be usable as a file name: letters, digits, '-', '_', '.', not starting '.'.
bool valid_record_id(const std::string& id);

}  // namespace bpmcal::calib
