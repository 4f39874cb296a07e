#pragma once
// The design-of-experiments part of a report: Pareto chart of standardised effects with Lenth's
// margins, half-normal plot, main-effect and interaction plots, response-surface contour with the
// optimum.
#include "reports/bar_chart.hpp"
#include "reports/doe_view.hpp"
#include "reports/figure.hpp"
#include "reports/html_report.hpp"

namespace bpmcal::reports {

void add_doe_sections(HtmlReport& report, const DoeView& data);

BarChart pareto_chart(const DoeView& data);
Figure half_normal_figure(const DoeView& data);
Figure main_effects_figure(const DoeView& data);
Figure interaction_figure(const DoeView& data, const InteractionView& interaction);
Figure surface_figure(const DoeView& data);

}  // namespace bpmcal::reports
