#pragma once
// The data-set part of a report: a summary table, the Weibull plot with its fit and confidence
// band, the strength histogram with the fitted density, critical force against height and mass
// with the size-effect fits, a selection of force–displacement curves, and the check findings.
#include "reports/dataset_view.hpp"
#include "reports/figure.hpp"
#include "reports/html_report.hpp"

namespace bpmcal::reports {

void add_dataset_sections(HtmlReport& report, const DatasetView& data);

// The figures on their own (tests and other reports use them).
Figure weibull_figure(const DatasetView& data);
Figure strength_histogram(const DatasetView& data);
Figure force_vs_size_figure(const DatasetView& data, bool against_mass);
Figure curves_figure(const DatasetView& data, int max_curves = 8);

}  // namespace bpmcal::reports
