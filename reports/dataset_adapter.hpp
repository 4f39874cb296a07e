#pragma once
// From the calibration layer's SPB data set and its analysis (calibration/labdata/) to the
// report's DatasetView: records become specimens in report units (mm, g, MPa), curves are shifted
// to start at contact, check problems become findings. The same code serves lab and virtual
// data sets, since both are calib::Dataset.
#include <string>

#include "calibration/labdata/dataset_checks.hpp"
#include "calibration/labdata/spb_record.hpp"
#include "reports/dataset_view.hpp"

namespace bpmcal::reports {

// source: the folder or file the data set was read from (echoed in the report).
DatasetView dataset_view(const calib::Dataset& dataset, const calib::DatasetAnalysis& analysis,
                         const std::string& source);

}  // namespace bpmcal::reports
