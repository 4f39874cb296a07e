#pragma once
// `bpmcal report`: one self-contained HTML report from whatever inputs are given — a calibration
// campaign, a lab (or virtual) SPB data set, a DoE design with measured responses — written as OUTDIR/report.html.
// Everything is computed and rendered in memory first and the file written atomically, so a bad
// input leaves no half-written report behind.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace bpmcal::reports {

struct ReportOptions {
  std::filesystem::path out_dir;                 // created if missing; report.html goes inside
  // The output folder of `bpmcal calibrate` (calibration.json, history.csv, best/). The measured
  // data set is then `dataset` when given, else the campaign's provenance.dataset; the simulated
  // one `simulated` when given, else the campaign's best/.
  std::optional<std::filesystem::path> campaign;
  std::optional<std::filesystem::path> dataset;  // SPB data set: folder, HDF5 bundle or long CSV (data/README.md)
  // A second data set of the same format compared with `dataset` — typically the virtual tests
  // of a calibrated material against the lab tests.
  std::optional<std::filesystem::path> simulated;
  std::optional<std::filesystem::path> design;   // DoE design CSV with response columns
  std::vector<std::string> responses;            // response columns of the design to analyse
  // A `bpmcal bed` output folder (issue 8): force/pressure-strain, product curve, t10-energy and
  // broken-bond figures; against record `bed_record` (empty: the first) of the lab bed data set
  // `bed_lab` when given. A campaign with bed targets adds its best_bed/ against its lab record.
  std::optional<std::filesystem::path> bed;
  std::optional<std::filesystem::path> bed_lab;
  std::string bed_record;
  std::string title = "bpmcal report";
};

struct ReportSummary {
  std::filesystem::path file;
  int figures = 0;
  std::vector<std::string> parts;  // "data set kallered-synthetic", "DoE response strength_MPa"
};

// Throws InputError (file:line: key: what) for bad or missing input.
ReportSummary run_report(const ReportOptions& options);

}  // namespace bpmcal::reports
