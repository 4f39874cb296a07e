// `bpmcal report OUTDIR [--campaign DIR] [--dataset DIR [--simulated DIR]] [--bed DIR [--bed-lab DIR]] [--design FILE.csv --response NAME ...] [--title T]`:
// a self-contained HTML report (reports/report_run.hpp does the work).
#include <iostream>

#include "app/command_registry.hpp"
#include "reports/report_run.hpp"

namespace bpmcal::cli {
namespace {

void setup_report(CLI::App& app) {
  auto opt = std::make_shared<reports::ReportOptions>();
  auto* cmd = app.add_subcommand(
      "report", "Write a self-contained HTML report (inline SVG plots, no scripts, no network) of a "
                "calibration campaign, a data set and/or a DoE analysis to OUTDIR/report.html");
  cmd->add_option("outdir", opt->out_dir, "Output folder (created if missing)")->required();
  cmd->add_option("--campaign", opt->campaign,
                  "Output folder of bpmcal calibrate (calibration.json, history.csv, best/): a calibration report");
  cmd->add_option("--dataset", opt->dataset, "SPB data set: folder (dataset.toml, index.csv, records/), HDF5 bundle (.h5) or long CSV"
                  " (with --campaign: the measured data set, overriding the campaign's record of it)");
  cmd->add_option("--simulated", opt->simulated,
                  "Second SPB data set (e.g. virtual tests) compared with --dataset (with --campaign: instead of best/)");
  cmd->add_option("--design", opt->design, "DoE design CSV with measured response columns");
  cmd->add_option("--response", opt->responses, "Response column of --design to analyse (repeatable)");
  cmd->add_option("--bed", opt->bed, "Output folder of bpmcal bed: force/pressure-strain, product curve, t10-energy, broken bonds");
  cmd->add_option("--bed-lab", opt->bed_lab, "Lab bed data set (data/bed/README.md) drawn against --bed");
  cmd->add_option("--bed-record", opt->bed_record, "Record of --bed-lab (default: the first)");
  cmd->add_option("--title", opt->title, "Report title")->capture_default_str();
  cmd->callback([opt]() {
    const reports::ReportSummary s = reports::run_report(*opt);
    std::cout << "wrote " << s.file.string() << " (" << s.figures << " figures";
    for (const auto& p : s.parts) std::cout << "; " << p;
    std::cout << ")\n";
  });
}

const CommandRegistration registration(80, setup_report);

}  // namespace
}  // namespace bpmcal::cli
