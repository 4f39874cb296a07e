#include "reports/report_run.hpp"

#include <algorithm>

#include "calibration/input_error.hpp"
#include "calibration/doe/design_csv.hpp"
#include "calibration/io/atomic_file.hpp"
#include "calibration/labdata/dataset_checks.hpp"
#include "calibration/labdata/dataset_import.hpp"
#include "calibration/labdata/dataset_statistics.hpp"
#include "reports/dataset_adapter.hpp"
#include "reports/comparison_section.hpp"
#include "reports/dataset_section.hpp"
#include "reports/doe_adapter.hpp"
#include "reports/doe_section.hpp"
#include "doe/analysis.hpp"
#include "doe/design_error.hpp"
#include "reports/html_report.hpp"

namespace bpmcal::reports {
namespace {

// "mean_strength_MPa" -> {"mean strength", "MPa"}: the unit is the part after the last '_' when
// the file follows the units-in-headers rule; a name without '_' has no unit.
std::pair<std::string, std::string> split_unit(const std::string& column) {
  const auto us = column.rfind('_');
  std::string name = us == std::string::npos ? column : column.substr(0, us);
  const std::string unit = us == std::string::npos ? "" : column.substr(us + 1);
  std::replace(name.begin(), name.end(), '_', ' ');
  return {name, unit};
}

}  // namespace

ReportSummary run_report(const ReportOptions& o) {
  if (o.simulated && !o.dataset) {
    throw InputError(o.simulated->string(), 0, "--simulated", "needs --dataset DIR, the measured data set to compare with");
  }
  if (!o.dataset && !o.design) {
    throw InputError("", 0, "report", "nothing to report: give --dataset DIR and/or --design FILE.csv --response NAME");
  }
  if (o.design && o.responses.empty()) {
    throw InputError(o.design->string(), 0, "--response", "a design needs at least one --response column to analyse");
  }
  if (o.out_dir.empty()) throw InputError("", 0, "OUTDIR", "an output folder is required");
  if (std::filesystem::exists(o.out_dir) && !std::filesystem::is_directory(o.out_dir)) {
    throw InputError(o.out_dir.string(), 0, "OUTDIR", "exists and is not a folder");
  }

  HtmlReport report(o.title);
  ReportSummary summary;
  std::string subtitle;
  auto load = [](const std::filesystem::path& dir) {
    const calib::Dataset ds = calib::load_dataset(dir);  // folder, HDF5 bundle or long CSV
    const calib::DatasetAnalysis an = calib::analyse_dataset(ds, calib::analysis_options_for(ds.info));
    const calib::DatasetStatistics st = calib::dataset_statistics(an);
    return dataset_view(ds, an, st, dir.string());
  };
  if (o.dataset) {
    const DatasetView view = load(*o.dataset);
    std::optional<DatasetView> sim;
    if (o.simulated) sim = load(*o.simulated);
    if (sim) add_comparison_section(report, view, *sim);
    add_dataset_sections(report, view);
    report.provenance("data set", o.dataset->string());
    summary.parts.push_back("data set " + view.name);
    subtitle = "Single particle breakage data set " + view.name;
    if (sim) {
      add_dataset_sections(report, *sim);
      report.provenance("simulated data set", o.simulated->string());
      summary.parts.push_back("simulated data set " + sim->name);
      subtitle += " against " + sim->name;
    }
  }
  if (o.design) {
    const calib::DesignFile file = calib::read_design_csv(o.design->string());
    for (const std::string& column : o.responses) {
      const Eigen::VectorXd y = calib::response_values(file, column);
      doe::AnalysisOptions ao;
      doe::AnalysisResult a;
      try {
        a = doe::analyze(file.design, y, column, ao);
      } catch (const doe::DesignError& e) {
        throw InputError(o.design->string(), 0, column, e.what());
      }
      const auto [name, unit] = split_unit(column);
      DoeView view = doe_view(a, file.design, file.factors, unit, ao.alpha);
      view.response = name;
      view.title = name + " (" + o.design->filename().string() + ")";
      view.source = o.design->string();
      add_doe_sections(report, view);
      summary.parts.push_back("DoE response " + column);
    }
    report.provenance("design", o.design->string());
    if (subtitle.empty()) subtitle = "Design of experiments " + o.design->filename().string();
    else subtitle += "; design of experiments " + o.design->filename().string();
  }
  report.subtitle(subtitle);
  summary.file = o.out_dir / "report.html";
  summary.figures = report.figure_count();
  io::write_file_atomic(summary.file, report.html());
  return summary;
}

}  // namespace bpmcal::reports
