#include "reports/plot.hpp"

#include <cmath>
#include <numbers>

#include "reports/number_format.hpp"

namespace bpmcal::reports {

void draw_marker(SvgWriter& w, Marker marker, double x, double y, double r,
                 const std::string& colour, bool hollow, double opacity) {
  const std::string fill = hollow ? "#ffffff" : colour;
  const std::string op = format_fixed(opacity, 3);
  const std::string sw = format_px(hollow ? 1.5 : 0.8);
  switch (marker) {
    case Marker::none: return;
    case Marker::circle:
      w.leaf("circle", {{"cx", format_px(x)}, {"cy", format_px(y)}, {"r", format_px(r)},
                        {"fill", fill}, {"fill-opacity", op}, {"stroke", colour},
                        {"stroke-width", sw}});
      return;
    case Marker::square:
      w.leaf("rect", {{"x", format_px(x - 0.9 * r)}, {"y", format_px(y - 0.9 * r)},
                      {"width", format_px(1.8 * r)}, {"height", format_px(1.8 * r)},
                      {"fill", fill}, {"fill-opacity", op}, {"stroke", colour},
                      {"stroke-width", sw}});
      return;
    case Marker::cross: {
      PathData d;
      d.move_to(x - r, y - r).line_to(x + r, y + r).move_to(x - r, y + r).line_to(x + r, y - r);
      w.leaf("path", {{"d", d.str()}, {"stroke", colour}, {"stroke-width", format_px(1.6)},
                      {"fill", "none"}});
      return;
    }
    case Marker::triangle:
    case Marker::diamond:
    case Marker::star: {
      PathData d;
      if (marker == Marker::triangle) {
        d.move_to(x, y - 1.15 * r).line_to(x + r, y + 0.75 * r).line_to(x - r, y + 0.75 * r);
      } else if (marker == Marker::diamond) {
        d.move_to(x, y - 1.2 * r).line_to(x + 1.2 * r, y).line_to(x, y + 1.2 * r).line_to(x - 1.2 * r, y);
      } else {
        // Five-pointed star, inner radius 0.45 of the outer one.
        for (int k = 0; k < 10; ++k) {
          const double a = -std::numbers::pi / 2 + k * std::numbers::pi / 5;
          const double rr = (k % 2 == 0 ? 1.6 : 0.72) * r;
          const double px = x + rr * std::cos(a), py = y + rr * std::sin(a);
          if (k == 0) d.move_to(px, py); else d.line_to(px, py);
        }
      }
      d.close();
      w.leaf("path", {{"d", d.str()}, {"fill", fill}, {"fill-opacity", op}, {"stroke",
              marker == Marker::star ? std::string("#000000") : colour}, {"stroke-width", sw}});
      return;
    }
  }
}

}  // namespace bpmcal::reports
