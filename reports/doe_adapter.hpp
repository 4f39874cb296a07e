#pragma once
// From the doe/ library's analysis of one response to the report's DoeView: effects on the
// Pareto scale the analysis chose, Lenth's margins or t critical values, half-normal scores,
// level means, and a response surface over the two strongest factors sampled from the fitted
// model (the others held at coded 0), with the stationary point when the model is second order.
#include <string>
#include <vector>

#include "doe/analysis.hpp"
#include "doe/design.hpp"
#include "doe/factor.hpp"
#include "reports/doe_view.hpp"

namespace bpmcal::reports {

// unit: the response's unit ("MPa"); factors: as coded in the design (may be empty: letters only).
DoeView doe_view(const doe::AnalysisResult& analysis, const doe::Design& design,
                 const std::vector<doe::Factor>& factors, const std::string& unit, double alpha = 0.05);

}  // namespace bpmcal::reports
