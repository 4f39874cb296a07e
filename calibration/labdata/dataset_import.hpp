#pragma once
// The other input forms of a data set (data/README.md):
//  - one long CSV, a row per sample: id,time_s,displacement_mm,force_N and optionally the
//    index columns (mass_g, height_mm, gap0_mm, critical_force_N, broken, mode, notes),
//    repeated on every row of a record (they must agree);
//  - raw rig logs, one file per test (the id is the file stem), delimited text (tab by
//    default) with a header, numbers with a decimal comma or point, and a column mapping from
//    our names (with the unit: time_s, displacement_mm, force_kN, ...) to the log's headers,
//    given on the command line or in the [import] table of a dataset.toml.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "calibration/labdata/spb_record.hpp"

namespace bpmcal::calib {

Dataset read_long_csv(const std::string& path, const DatasetInfo& info);

struct RawLogOptions {
  char delimiter = '\t';
  bool decimal_comma = true;     // accept "12,5" (a '.' decimal mark is accepted as well)
  int skip_lines = 0;            // preamble lines before the header
  // our column (quantity_unit) -> the log's header; quantities: time, displacement, force.
  std::map<std::string, std::string> columns;
};

// The [import] table of a dataset.toml (absent: defaults, no columns).
RawLogOptions raw_log_options_from_toml(const std::string& toml_path);
// "time_s=Tid,displacement_mm=Position,force_kN=Kraft" on top of `base`.
RawLogOptions raw_log_options_with_mapping(RawLogOptions base, const std::string& mapping);

// index_csv (optional, "" for none) supplies mass, height, ... per id.
Dataset read_raw_logs(const std::vector<std::string>& files, const RawLogOptions& opt, const DatasetInfo& info,
                      const std::string& index_csv);

// Folder, HDF5 bundle or long CSV (.csv, default metadata), by what `path` is.
Dataset load_dataset(const std::filesystem::path& path);

}  // namespace bpmcal::calib
