#include "reports/report_run.hpp"

#include "calibration/input_error.hpp"
#include "calibration/io/atomic_file.hpp"
#include "calibration/labdata/dataset_checks.hpp"
#include "calibration/labdata/dataset_folder.hpp"
#include "calibration/labdata/dataset_statistics.hpp"
#include "reports/dataset_adapter.hpp"
#include "reports/dataset_section.hpp"
#include "reports/html_report.hpp"

namespace bpmcal::reports {

ReportSummary run_report(const ReportOptions& o) {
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
  if (o.dataset) {
    const calib::Dataset ds = calib::read_dataset_folder(*o.dataset);
    const calib::DatasetAnalysis an = calib::analyse_dataset(ds, calib::analysis_options_for(ds.info));
    const calib::DatasetStatistics st = calib::dataset_statistics(an);
    const DatasetView view = dataset_view(ds, an, st, o.dataset->string());
    add_dataset_sections(report, view);
    report.provenance("data set", o.dataset->string());
    summary.parts.push_back("data set " + view.name);
    subtitle = "Single particle breakage data set " + view.name;
  }
  if (o.design) {
    throw InputError(o.design->string(), 0, "--design", "DoE reports need the doe/ analysis (branch doe), not merged yet");
  }
  report.subtitle(subtitle);
  summary.file = o.out_dir / "report.html";
  summary.figures = report.figure_count();
  io::write_file_atomic(summary.file, report.html());
  return summary;
}

}  // namespace bpmcal::reports
