#pragma once
// Colours of the reports. Series take the Okabe–Ito palette (Okabe & Ito 2008, "Color Universal
// Design", yellow swapped for an indigo that shows as a thin line), distinguishable with the common colour-vision deficiencies and in greyscale print;
// contour fills take viridis (van der Walt & Smith 2015), perceptually uniform and monotonic in
// lightness, sampled at its nine published anchor colours and interpolated linearly in sRGB.
#include <string>

namespace bpmcal::reports {

// The i-th series colour ("#0072b2", ...), cycling after eight.
std::string series_colour(int index);

// Viridis at u in [0, 1] (clamped) as "#rrggbb".
std::string viridis(double u);

// Neutral tones used by every figure, so all plots of a report look alike.
inline constexpr const char* kInk = "#222222";        // text, axes
inline constexpr const char* kGrid = "#e3e3e3";       // grid lines
inline constexpr const char* kMuted = "#666666";      // tick labels, captions
inline constexpr const char* kReference = "#b2182b";  // reference lines (margins, limits)

}  // namespace bpmcal::reports
