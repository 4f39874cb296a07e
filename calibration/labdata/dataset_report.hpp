#pragma once
// What `bpmcal data check` and `bpmcal data stats` print: a brief text report for people and a
// JSON document with stable keys for calibration and reports (format "bpmcal-spb-stats",
// version 1; keys documented in data/README.md). Units are in the key names.
#include <string>

#include <nlohmann/json.hpp>

#include "calibration/labdata/dataset_statistics.hpp"
#include "calibration/labdata/spb_record.hpp"

namespace bpmcal::calib {

std::string check_report_text(const Dataset& ds, const DatasetAnalysis& an);
std::string statistics_text(const Dataset& ds, const DatasetStatistics& st);
// The Weibull-plot table as CSV (units in the header), one row per broken rock, for reports.
std::string weibull_plot_csv(const DatasetStatistics& st);
// `options` (the detection and check settings used) is echoed into the document.
nlohmann::ordered_json statistics_json(const Dataset& ds, const std::string& source, const AnalysisOptions& options,
                                       const DatasetAnalysis& an, const DatasetStatistics& st);

}  // namespace bpmcal::calib
