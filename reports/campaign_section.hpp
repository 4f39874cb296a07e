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
// A response surface, or the sentence saying why it is left out: a surrogate that is a constant
// or does not predict (R²_pred below the calibration's 0.5), a grid that is flat. caption says
// exactly what the figure draws (the red measured line only when the measured value lies in the
// predicted range), or why it is left out.
struct SurfaceFigure {
  std::string target;            // "objective" or the target's name
  std::optional<Figure> figure;  // nullopt: left out
  std::string caption;
};
// Surrogate objective (log10) over the first two active parameters, natural units on the axes;
// left out when any target's surrogate is left out.
SurfaceFigure objective_surface(const CampaignView& campaign);
// One per target surrogate: the predicted target, with its measured value as a red line.
std::vector<SurfaceFigure> target_surfaces(const CampaignView& campaign);

}  // namespace bpmcal::reports
