#pragma once
// "Nice" axis ticks: values a person would write on graph paper.
//
// Linear axes use steps of 1, 2 or 5 times a power of ten (Heckbert, "Nice numbers for graph
// labels", Graphics Gems 1990): the raw step (hi - lo) / target is rounded to the nearest of
// 1, 2, 5, 10 on a log scale, and the axis is widened outwards to whole steps ("loose" labels), so
// that the first and last tick are the ends of the axis.
//
// Log10 axes tick at decades when the data span at least 1.5 decades (every k-th decade when
// there are too many), else at the 1-2-5 sequence (10, 20, 50, 100 ...), and when even that gives
// fewer than three ticks (a range such as 12..18) they fall back to linear nice ticks, still
// placed on the log scale.
//
// Weibull-probability axes tick at the conventional probabilities of Weibull paper (0.1 %, 1 %,
// 10 %, 50 %, 90 %, 99 % first, then 2 %, 5 %, 20 % ...), chosen greedily in that priority order
// while keeping a minimum distance in transformed units, so labels never collide.
#include <string>
#include <vector>

#include "reports/axis_scale.hpp"

namespace bpmcal::reports {

struct Ticks {
  double lo = 0.0, hi = 1.0;        // the axis range the ticks call for (data units)
  std::vector<double> values;       // labelled ticks, ascending, all within [lo, hi]
  std::vector<std::string> labels;  // one per value
  std::vector<double> minor;        // unlabelled ticks (log axes: 2..9 within each decade)
};

// 1, 2 or 5 times a power of ten, nearest to `raw_step` > 0 on a log scale (Heckbert's rounding:
// the mantissa m -> 1 for m < 1.5, 2 for m < 3, 5 for m < 7, else 10).
double nice_step(double raw_step);

// Linear ticks covering [lo, hi] with about `target` intervals. lo == hi is widened around it.
Ticks linear_ticks(double lo, double hi, int target);
// Log10 ticks covering [lo, hi], 0 < lo <= hi.
Ticks log10_ticks(double lo, double hi, int target);
// Weibull-probability ticks covering [lo, hi], 0 < lo <= hi < 1; no two ticks closer than
// `min_separation` in ln(-ln(1-F)) units. Labels are percentages ("1 %", "63.2 %").
Ticks weibull_ticks(double lo, double hi, double min_separation);

// Label of a linear tick at `value` for a step `step`: as many decimals as the step needs, in
// scientific notation ("2e+06") for very large or very small values.
std::string tick_label(double value, double step);

}  // namespace bpmcal::reports
