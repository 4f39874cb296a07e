#pragma once
// The three axis scales a report needs and the map from data values to pixels.
//
//  - linear:  t(v) = v
//  - log10:   t(v) = log10 v                     (v > 0; size effect, stiffness over decades)
//  - weibull: t(F) = ln(-ln(1 - F)), 0 < F < 1   (Weibull probability paper: a two-parameter
//             Weibull sample with modulus m plots as a straight line of slope m against ln x,
//             since ln(-ln(1-F)) = m ln x - m ln x0; Weibull 1951)
//
// A plot is drawn in transformed space: pixel = offset + (t(v) - t(lo)) / (t(hi) - t(lo)) * length.
#include <string>

namespace bpmcal::reports {

enum class ScaleKind { linear, log10, weibull };

// The transform t() above. Values outside the scale's domain (v <= 0 on log10, F outside (0, 1)
// on weibull) give NaN; callers drop such points rather than draw them.
double scale_transform(ScaleKind kind, double value);
// Inverse of scale_transform.
double scale_inverse(ScaleKind kind, double t);
// True when `value` is inside the scale's domain.
bool scale_accepts(ScaleKind kind, double value);

// Maps a data interval [lo, hi] onto the pixel interval [pixel_lo, pixel_hi]. For a y axis the
// pixel interval is reversed (pixel_lo at the bottom, larger than pixel_hi), as SVG y grows down.
struct AxisMap {
  ScaleKind kind = ScaleKind::linear;
  double lo = 0.0, hi = 1.0;              // data units
  double pixel_lo = 0.0, pixel_hi = 1.0;  // px

  double operator()(double value) const;
};

}  // namespace bpmcal::reports
