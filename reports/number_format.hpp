#pragma once
// Deterministic, locale-independent number formatting for SVG coordinates, tick labels and table
// cells. Built on std::to_chars, which never consults the C locale (printf would write "12,5" under
// a Swedish locale) and gives the same digits on every conforming platform, so that a report is
// byte-for-byte reproducible.
#include <string>

namespace bpmcal::reports {

// Fixed notation with at most `decimals` digits after the point, trailing zeros and a trailing
// point removed, and "-0" written as "0". format_fixed(3.14159, 2) == "3.14", (2.50, 2) == "2.5".
std::string format_fixed(double value, int decimals);

// An SVG coordinate or length in pixels: two decimals (1/100 px is far below what a screen shows).
std::string format_px(double px);

// A value for a table cell or an annotation with `significant` significant digits, in fixed
// notation for 1e-4 <= |value| < 1e6 and scientific ("1.23e+09") outside. NaN is "–" (en dash),
// infinities "∞"/"−∞".
std::string format_significant(double value, int significant);

}  // namespace bpmcal::reports
