#pragma once
// Measured against simulated: two data sets of the same record type (DESIGN.md: a virtual test
// produces the same records as the rig) side by side — the statistics in one table, both Weibull
// samples and fits on one Weibull plot, both empirical distribution functions with their
// two-sample Kolmogorov–Smirnov distance, both strength histograms, and force–displacement curves of both overlaid.
#include "reports/dataset_view.hpp"
#include "reports/figure.hpp"
#include "reports/html_report.hpp"

namespace bpmcal::reports {

void add_comparison_section(HtmlReport& report, const DatasetView& measured, const DatasetView& simulated);

Figure comparison_weibull_figure(const DatasetView& measured, const DatasetView& simulated);
Figure comparison_cdf_figure(const DatasetView& measured, const DatasetView& simulated);
// Both strength histograms on common bins, as densities (fraction of broken rocks per MPa) so
// that samples of different sizes compare.
Figure comparison_histogram_figure(const DatasetView& measured, const DatasetView& simulated);
Figure comparison_curves_figure(const DatasetView& measured, const DatasetView& simulated, int per_set = 5);

// Two-sample Kolmogorov–Smirnov distance sup |F1(x) - F2(x)| of the broken rocks' strengths.
double two_sample_ks(const DatasetView& a, const DatasetView& b);

}  // namespace bpmcal::reports
