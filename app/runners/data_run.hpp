#pragma once
// The library side of `bpmcal data check|stats|import|synth` (STYLE.md thin CLI: the CLI file
// only binds these options to CLI11; tests call the run functions directly). Each returns the
// exit status; bad input throws InputError (exit 2 from main), and no output file or folder
// appears unless it is complete (StagingDir, write-and-rename).
#include <iosfwd>
#include <string>
#include <vector>

#include "calibration/labdata/spb_synth.hpp"

namespace bpmcal::calib {

struct DataCheckOptions {
  std::string dataset;   // folder or HDF5 bundle
  bool strict = false;   // warnings fail too
};
// 0 clean (notes and, unless strict, warnings allowed), 1 when any error (or warning if strict).
int run_data_check(const DataCheckOptions& o, std::ostream& out);

struct DataStatsOptions {
  std::string dataset;
  bool json = false;       // JSON on stdout instead of the text report
  std::string out;         // also write the JSON here (atomically); "" none
  std::string weibull_csv; // write the Weibull-plot table here (atomically); "" none
  double confidence = 0.95;
};
int run_data_stats(const DataStatsOptions& o, std::ostream& out);

struct DataImportOptions {
  std::vector<std::string> inputs;
  std::string from = "auto";   // auto, folder, bundle, long, raw
  std::string out;             // a folder, or a bundle when it ends in .h5/.hdf5
  std::string info;            // dataset.toml for metadata (and [import] for raw logs)
  std::string index;           // index.csv for raw logs
  std::string columns;         // raw-log mapping "time_s=Tid,force_kN=Kraft,..."
  std::string delimiter;       // raw logs: "tab" (default), ",", ";"
  int skip_lines = -1;         // raw logs: preamble lines (-1: from --info or 0)
  bool point_decimal = false;  // raw logs: '.' only (default accepts a decimal comma)
  bool keep_errors = false;    // write even when the checks find errors
  bool force = false;          // replace an existing output
};
int run_data_import(const DataImportOptions& o, std::ostream& out);

struct DataSynthOptions {
  SynthOptions synth;
  std::string out;
  bool force = false;
};
int run_data_synth(const DataSynthOptions& o, std::ostream& out);

}  // namespace bpmcal::calib
