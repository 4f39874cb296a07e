#pragma once
// From the calibration layer's SPB data set and its analysis (calibration/labdata/) to the
// report's DatasetView: records become specimens in report units (mm, g, MPa), curves are shifted
// to start at contact, check problems become findings. The same code serves lab and virtual
// data sets, since both are calib::Dataset.
#include <string>

#include "calibration/labdata/dataset_checks.hpp"
#include "calibration/labdata/dataset_statistics.hpp"
#include "calibration/labdata/spb_record.hpp"
#include "reports/dataset_view.hpp"

namespace bpmcal::reports {

// What the data set is (lab, synthetic reconstruction, other synthetic, virtual tests), from its
// dataset.toml.
DatasetKind dataset_kind(const calib::DatasetInfo& info);

// source: the folder or file the data set was read from (echoed in the report).
DatasetView dataset_view(const calib::Dataset& dataset, const calib::DatasetAnalysis& analysis,
                         const calib::DatasetStatistics& statistics, const std::string& source);

// Covariance of (shape k, ln scale) of a censored Weibull fit: the inverse of the observed
// information, by central differences of calib::weibull_log_likelihood at the estimate (step
// 1e-4 relative; the log-likelihood is smooth, so the truncation error is ~1e-8 relative).
// Returns {var k, var ln s, cov}. The labdata fit gives standard errors but not the covariance,
// which the delta-method band needs.
struct WeibullCovariance {
  double var_shape = 0, var_ln_scale = 0, cov = 0;
};
WeibullCovariance weibull_covariance(const std::vector<double>& failures, const std::vector<double>& censored,
                                     double shape, double scale);

}  // namespace bpmcal::reports
