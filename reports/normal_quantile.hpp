#pragma once
// Standard normal quantile Phi^-1(p), 0 < p < 1, for confidence bands. Acklam's rational
// approximation (relative error below 1.15e-9) refined by one Halley step on erfc, which brings it
// to about machine precision.
namespace bpmcal::reports {

double normal_quantile(double p);

}  // namespace bpmcal::reports
