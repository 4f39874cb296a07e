#pragma once
// What every chart of a report shares: the Plot interface (a chart renders itself to one
// self-contained <svg> element), series styles and markers, and the typography.
//
// Design note. A chart is a value: series are copied in, nothing is drawn until svg() is called,
// and svg() is a pure function of that value, so the same chart always gives the same bytes.
// svg() takes an id prefix because several SVGs inlined in one HTML document share one id
// namespace (clip paths, titles); the HTML report hands out "fig1", "fig2", ...
#include <string>
#include <string_view>

#include "reports/svg_writer.hpp"

namespace bpmcal::reports {

class Plot {
public:
  virtual ~Plot() = default;
  virtual std::string svg(std::string_view id) const = 0;
  virtual const std::string& title() const = 0;
};

enum class Marker { none, circle, square, triangle, diamond, cross, star };

struct Style {
  std::string colour{};          // "#rrggbb"; empty = the next palette colour
  double line_width_px = 1.8;    // lines, steps, reference lines, marker outlines
  std::string dash{};            // SVG stroke-dasharray ("6 3"); empty = solid
  Marker marker = Marker::none;  // scatter defaults to circle
  double marker_size_px = 4.0;   // marker radius
  double opacity = 1.0;          // fill opacity of bands, bars, histograms and markers
  bool hollow = false;           // open markers (e.g. censored, unbroken rocks)
};

// Typography shared by all charts and the HTML page (DejaVu Sans ships with Debian's fonts).
inline constexpr const char* kFontFamily = "DejaVu Sans, Helvetica, Arial, sans-serif";
inline constexpr double kTitleFontPx = 15.0;
inline constexpr double kLabelFontPx = 13.0;
inline constexpr double kTickFontPx = 11.5;
// Mean advance width of DejaVu Sans per em, for laying out labels without a font engine.
inline constexpr double kCharWidthEm = 0.64;

inline double text_width_px(std::string_view text, double font_px) {
  // Count code points, not bytes (µ, ², – are two or three bytes in UTF-8).
  double n = 0;
  for (char c : text) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80 ? 1.0 : 0.0;
  return n * kCharWidthEm * font_px;
}

// Draws `marker` centred on (x, y) px.
void draw_marker(SvgWriter& w, Marker marker, double x, double y, double radius_px,
                 const std::string& colour, bool hollow, double opacity);

}  // namespace bpmcal::reports
