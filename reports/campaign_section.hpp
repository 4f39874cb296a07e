#pragma once
// The calibration-campaign part of a report (the output folder of `bpmcal calibrate`):
//  - overview: a summary of the run (material, data set and checksum, engine version, date,
//    evaluations, virtual tests), the calibrated parameters with standard errors, identifiability
//    and the screening decision, the parameter correlations as a heat table, and the targets
//    achieved against measured;
//  - search: the screening's Pareto charts (|main effect| / Lenth's margin), the optimiser's
//    convergence, the surrogate response surfaces over the first two active parameters, the
//    fitting rounds and the spec the campaign ran.
// The measured-against-simulated comparison (comparison_section.hpp) goes between the two.
#include <optional>
#include <string>
#include <vector>

#include "reports/bar_chart.hpp"
#include "reports/campaign_view.hpp"
#include "reports/figure.hpp"
#include "reports/html_report.hpp"

namespace bpmcal::reports {

// dataset_check: a sentence on whether the measured data set read for the report matches the
// checksum recorded by the campaign ("" when not checked).
void add_campaign_overview(HtmlReport& report, const CampaignView& campaign, const std::string& dataset_check);
void add_campaign_search(HtmlReport& report, const CampaignView& campaign);

// The unit a target is shown in and the factor from the file's unit (Pa -> MPa: 1e-6).
struct DisplayUnit {
  double factor = 1;
  std::string unit;
};
DisplayUnit target_display_unit(const std::string& name, const std::string& units);

// The figures on their own (tests use them).
std::vector<BarChart> screening_charts(const CampaignView& campaign);
Figure convergence_figure(const CampaignView& campaign);
// Surrogate objective (log10) over the first two active parameters, natural units on the axes;
// nullopt with fewer than two active parameters or a target without a surrogate.
std::optional<Figure> objective_surface_figure(const CampaignView& campaign);
// One figure per target surrogate: the predicted target, with its measured value as a line.
std::vector<Figure> target_surface_figures(const CampaignView& campaign);

}  // namespace bpmcal::reports
