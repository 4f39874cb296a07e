#include "reports/bar_chart.hpp"

#include <algorithm>
#include <cmath>

#include "reports/axis_scale.hpp"
#include "reports/colour.hpp"
#include "reports/nice_ticks.hpp"
#include "reports/number_format.hpp"

namespace bpmcal::reports {

struct BarChart::Layout {
  double width = 0, height = 0;
  double left = 0, top = 0, plot_w = 0, plot_h = 0, row = 0;
  AxisMap x;
  Ticks ticks;
};

namespace {

std::string value_text(double v) { return format_significant(v, 3); }

}  // namespace

BarChart::BarChart(std::string title, std::string value_label)
    : title_(std::move(title)), value_label_(std::move(value_label)) {}

BarChart& BarChart::size(double width_px, double height_px) {
  width_ = width_px;
  height_ = height_px;
  return *this;
}

BarChart& BarChart::bar(std::string category, double value, std::string colour) {
  if (colour.empty()) colour = series_colour(0);
  bars_.push_back({std::move(category), value, std::move(colour)});
  return *this;
}

BarChart& BarChart::reference(double value, std::string label, Style style) {
  if (style.colour.empty()) style.colour = kReference;
  if (style.dash.empty()) style.dash = "6 4";
  refs_.push_back({value, std::move(label), std::move(style)});
  return *this;
}

BarChart::Layout BarChart::layout() const {
  Layout l;
  const double top = title_.empty() ? 14.0 : 40.0;
  // Room above the plot for the reference-line labels.
  const double ref_room = refs_.empty() ? 0.0 : 16.0;
  const double bottom = 50.0;
  const double n = std::max<double>(1.0, static_cast<double>(bars_.size()));
  l.width = width_;
  l.height = height_ > 0 ? height_ : top + ref_room + 26.0 * n + 8.0 + bottom;
  double label_w = 0;
  for (const auto& b : bars_) label_w = std::max(label_w, text_width_px(b.category, kTickFontPx));
  l.left = std::max(48.0, 14.0 + label_w);
  l.top = top + ref_room;
  // The printed value right of the longest bar: room for the widest one, so that no value runs
  // off the chart or back over its bar.
  double value_room = 30.0;
  for (const auto& b : bars_) value_room = std::max(value_room, 8.0 + text_width_px(value_text(b.value), kTickFontPx));
  l.plot_w = width_ - l.left - 18.0 - value_room;
  l.plot_h = l.height - l.top - bottom;
  l.row = l.plot_h / n;
  // Rows no lower than a value label, or the labels of neighbouring bars would run into each other.
  if (l.row < kTickFontPx + 4) {
    l.row = kTickFontPx + 4;
    l.plot_h = l.row * n;
    l.height = l.top + l.plot_h + bottom;
  }
  double lo = 0.0, hi = 0.0;
  for (const auto& b : bars_) {
    lo = std::min(lo, b.value);
    hi = std::max(hi, b.value);
  }
  for (const auto& r : refs_) {
    lo = std::min(lo, r.value);
    hi = std::max(hi, r.value);
  }
  l.ticks = linear_ticks(lo, hi, std::max(2, static_cast<int>(std::lround(l.plot_w / 90.0))));
  l.x = {ScaleKind::linear, l.ticks.lo, l.ticks.hi, l.left, l.left + l.plot_w};
  return l;
}

double BarChart::value_px(double value) const { return layout().x(value); }

double BarChart::bar_centre_px(std::size_t k) const {
  const Layout l = layout();
  return l.top + l.row * (static_cast<double>(k) + 0.5);
}

void BarChart::draw_bars(SvgWriter& w, const Layout& l, double zero) const {
  std::vector<double> ref_px;
  for (const auto& r : refs_) ref_px.push_back(l.x(r.value));
  w.open("g", {{"class", "bars"}, {"font-size", format_px(kTickFontPx)}});
  for (std::size_t k = 0; k < bars_.size(); ++k) {
    const Bar& b = bars_[k];
    const double cy = l.top + l.row * (static_cast<double>(k) + 0.5);
    const double h = std::min(18.0, 0.7 * l.row);
    const double xv = l.x(b.value);
    w.leaf("rect", {{"x", format_px(std::min(zero, xv))}, {"y", format_px(cy - h / 2)},
                    {"width", format_px(std::abs(xv - zero))}, {"height", format_px(h)},
                    {"fill", b.colour}});
    w.text("text", {{"x", format_px(l.left - 8)}, {"y", format_px(cy)}, {"dy", "0.35em"},
                    {"text-anchor", "end"}, {"fill", kInk}},
           b.category);
    // The value beyond the bar's end, clear of it by 4 px; a negative bar's value to its left,
    // unless that would run into the category labels, then right of the zero line. A reference
    // line through the label pushes it past the line, so that the dashes do not strike it out.
    const bool neg = b.value < 0;
    const std::string v = value_text(b.value);
    const double tw = text_width_px(v, kTickFontPx);
    const bool to_left = neg && xv - 4 - tw >= l.left;
    double x = to_left ? xv - 4 : (neg ? zero + 4 : xv + 4);
    for (bool moved = true; moved;) {
      moved = false;
      for (double r : ref_px) {
        const double a = to_left ? x - tw : x, e = to_left ? x : x + tw;
        if (r < a - 2 || r > e + 2) continue;
        x = to_left ? r - 4 : r + 4;
        moved = true;
      }
    }
    w.text("text", {{"x", format_px(x)}, {"y", format_px(cy)}, {"dy", "0.35em"},
                    {"text-anchor", to_left ? "end" : "start"}, {"fill", kMuted}},
           v);
  }
  w.close();
}

void BarChart::draw_references(SvgWriter& w, const Layout& l) const {
  // Labels alternate sides of their lines (first to the left, then to the right, ...), so two
  // close lines such as Lenth's ME and SME keep readable labels; a label that would leave the
  // chart goes to the other side.
  const double bottom = l.top + l.plot_h;
  bool left_side = true;
  for (const auto& r : refs_) {
    const double x = l.x(r.value);
    PathData d;
    d.move_to(x, l.top - 4).line_to(x, bottom);
    w.leaf("path", {{"d", d.str()}, {"fill", "none"}, {"stroke", r.style.colour},
                    {"stroke-width", format_px(r.style.line_width_px)}, {"stroke-dasharray", r.style.dash}});
    const std::string text = r.label + " = " + value_text(r.value);
    const double tw = text_width_px(text, kTickFontPx);
    bool left = left_side;
    if (left && x - 3 - tw < 2) left = false;
    if (!left && x + 3 + tw > l.width - 2 && x - 3 - tw >= 2) left = true;
    w.text("text", {{"x", format_px(left ? x - 3 : x + 3)}, {"y", format_px(l.top - 7)},
                    {"text-anchor", left ? "end" : "start"}, {"font-size", format_px(kTickFontPx)},
                    {"fill", r.style.colour}},
           text);
    left_side = !left;
  }
}

std::string BarChart::svg(std::string_view id) const {
  const Layout l = layout();
  const std::string sid(id);
  SvgWriter w(l.width, l.height, {{"font-family", kFontFamily}, {"role", "img"},
                                  {"aria-labelledby", sid + "-title"}, {"class", "bpm-figure"}});
  w.text("title", {{"id", sid + "-title"}}, title_);
  w.leaf("rect", {{"width", format_px(l.width)}, {"height", format_px(l.height)}, {"fill", "#ffffff"}});
  const double bottom = l.top + l.plot_h;
  PathData grid;
  for (double v : l.ticks.values) grid.move_to(l.x(v), l.top).line_to(l.x(v), bottom);
  w.leaf("path", {{"d", grid.str()}, {"stroke", kGrid}, {"stroke-width", "1"}, {"fill", "none"}});

  const double zero = l.x(0.0);
  draw_bars(w, l, zero);
  draw_references(w, l);
  w.leaf("rect", {{"class", "plot-area"}, {"x", format_px(l.left)}, {"y", format_px(l.top)}, {"width", format_px(l.plot_w)},
                  {"height", format_px(l.plot_h)}, {"fill", "none"}, {"stroke", "none"}});

  w.open("g", {{"class", "axes"}, {"fill", kMuted}, {"font-size", format_px(kTickFontPx)}});
  PathData axis;
  axis.move_to(l.left, bottom).line_to(l.left + l.plot_w, bottom);
  axis.move_to(zero, l.top).line_to(zero, bottom);
  for (double v : l.ticks.values) axis.move_to(l.x(v), bottom).line_to(l.x(v), bottom + 5);
  w.leaf("path", {{"d", axis.str()}, {"stroke", kInk}, {"stroke-width", "1"}, {"fill", "none"}});
  for (std::size_t k = 0; k < l.ticks.values.size(); ++k) {
    w.text("text", {{"x", format_px(l.x(l.ticks.values[k]))}, {"y", format_px(bottom + 18)},
                    {"text-anchor", "middle"}},
           l.ticks.labels[k]);
  }
  w.text("text", {{"x", format_px(l.left + l.plot_w / 2)}, {"y", format_px(l.height - 10)},
                  {"text-anchor", "middle"}, {"font-size", format_px(kLabelFontPx)}, {"fill", kInk}},
         value_label_);
  w.close();
  if (!title_.empty()) {
    w.text("text", {{"x", format_px(l.width / 2)}, {"y", "24"}, {"text-anchor", "middle"},
                    {"font-size", format_px(kTitleFontPx)}, {"font-weight", "bold"}, {"fill", kInk}},
           title_);
  }
  return w.finish();
}

}  // namespace bpmcal::reports
