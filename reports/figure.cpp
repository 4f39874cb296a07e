#include "reports/figure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "reports/colour.hpp"
#include "reports/number_format.hpp"

namespace bpmcal::reports {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Extent {
  double lo = kInf, hi = -kInf;
  void add(ScaleKind kind, double v) {
    if (!scale_accepts(kind, v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
};

// Ticks for one axis: the data extent (or the fixed ends) widened to nice values. length_px sets
// how many ticks fit: about one per 90 px along x, per 55 px along y.
Ticks axis_ticks(const Axis& axis, Extent e, double length_px, bool vertical) {
  if (axis.include_zero && axis.scale == ScaleKind::linear) {
    e.lo = std::min(e.lo, 0.0);
    e.hi = std::max(e.hi, 0.0);
  }
  if (axis.min) e.lo = *axis.min;
  if (axis.max) e.hi = *axis.max;
  if (e.empty()) {
    e.lo = axis.scale == ScaleKind::linear ? 0.0 : axis.scale == ScaleKind::log10 ? 1.0 : 0.01;
    e.hi = axis.scale == ScaleKind::linear ? 1.0 : axis.scale == ScaleKind::log10 ? 10.0 : 0.99;
  }
  const int target = std::max(2, static_cast<int>(std::lround(length_px / (vertical ? 55.0 : 90.0))));
  Ticks t;
  switch (axis.scale) {
    case ScaleKind::linear: t = linear_ticks(e.lo, e.hi, target); break;
    case ScaleKind::log10: t = log10_ticks(e.lo, e.hi, target); break;
    case ScaleKind::weibull: {
      // Two passes: the first finds the axis ends, which set the px per transformed unit.
      const Ticks ends = weibull_ticks(e.lo, e.hi, 0.0);
      const double span = scale_transform(ScaleKind::weibull, axis.max ? *axis.max : ends.hi) -
                          scale_transform(ScaleKind::weibull, axis.min ? *axis.min : ends.lo);
      const double min_gap_px = vertical ? 17.0 : 40.0;
      t = weibull_ticks(e.lo, e.hi, min_gap_px * span / length_px);
      break;
    }
  }
  if (axis.min || axis.max) {
    // Fixed ends: keep them exactly and drop the ticks outside.
    if (axis.min) t.lo = *axis.min;
    if (axis.max) t.hi = *axis.max;
    const double slack = 1e-9 * (std::abs(t.hi) + std::abs(t.lo));
    Ticks kept;
    kept.lo = t.lo;
    kept.hi = t.hi;
    for (std::size_t k = 0; k < t.values.size(); ++k) {
      if (t.values[k] >= t.lo - slack && t.values[k] <= t.hi + slack) {
        kept.values.push_back(t.values[k]);
        kept.labels.push_back(t.labels[k]);
      }
    }
    for (double m : t.minor) {
      if (m >= t.lo && m <= t.hi) kept.minor.push_back(m);
    }
    t = std::move(kept);
  }
  return t;
}

double max_label_width(const Ticks& t, double font_px) {
  double w = 0;
  for (const auto& l : t.labels) w = std::max(w, text_width_px(l, font_px));
  return w;
}

std::vector<Attr> stroke_attrs(const Style& s, const std::string& colour) {
  std::vector<Attr> a = {{"fill", "none"},
                         {"stroke", colour},
                         {"stroke-width", format_px(s.line_width_px)},
                         {"stroke-linejoin", "round"},
                         {"stroke-linecap", "round"}};
  if (!s.dash.empty()) a.emplace_back("stroke-dasharray", s.dash);
  return a;
}

}  // namespace

Figure::Figure(std::string title, Axis x, Axis y)
    : title_(std::move(title)), x_axis_(std::move(x)), y_axis_(std::move(y)) {}

Figure& Figure::size(double width_px, double height_px) {
  width_ = width_px;
  height_ = height_px;
  return *this;
}

Figure& Figure::legend(LegendPosition position) {
  legend_ = position;
  return *this;
}

Figure& Figure::add(Kind kind, std::string label, std::vector<double> x, std::vector<double> y,
                    std::vector<double> y2, Style style) {
  if (style.colour.empty()) style.colour = series_colour(next_colour_++);
  series_.push_back({kind, std::move(label), std::move(x), std::move(y), std::move(y2), std::move(style)});
  return *this;
}

Figure& Figure::line(std::string label, std::vector<double> x, std::vector<double> y, Style style) {
  return add(Kind::line, std::move(label), std::move(x), std::move(y), {}, std::move(style));
}

Figure& Figure::scatter(std::string label, std::vector<double> x, std::vector<double> y, Style style) {
  if (style.marker == Marker::none) style.marker = Marker::circle;
  return add(Kind::scatter, std::move(label), std::move(x), std::move(y), {}, std::move(style));
}

Figure& Figure::steps(std::string label, std::vector<double> x, std::vector<double> y, Style style) {
  return add(Kind::steps, std::move(label), std::move(x), std::move(y), {}, std::move(style));
}

Figure& Figure::band(std::string label, std::vector<double> x, std::vector<double> lo,
                     std::vector<double> hi, Style style) {
  if (style.opacity == 1.0) style.opacity = 0.2;
  return add(Kind::band, std::move(label), std::move(x), std::move(lo), std::move(hi), std::move(style));
}

Figure& Figure::histogram(std::string label, std::vector<double> edges, std::vector<double> counts,
                          Style style) {
  if (style.opacity == 1.0) style.opacity = 0.75;
  return add(Kind::histogram, std::move(label), std::move(edges), std::move(counts), {}, std::move(style));
}

Figure& Figure::hline(double y, std::string label, Style style) {
  if (style.colour.empty()) style.colour = kReference;
  if (style.dash.empty()) style.dash = "6 4";
  return add(Kind::hline, std::move(label), {}, {y}, {}, std::move(style));
}

Figure& Figure::vline(double x, std::string label, Style style) {
  if (style.colour.empty()) style.colour = kReference;
  if (style.dash.empty()) style.dash = "6 4";
  return add(Kind::vline, std::move(label), {x}, {}, {}, std::move(style));
}

Figure& Figure::annotate(double x, double y, std::string text) {
  notes_.push_back({x, y, std::move(text)});
  return *this;
}

Figure& Figure::contour(Grid2D field, ContourOptions options) {
  field_ = std::move(field);
  contour_options_ = std::move(options);
  if (!x_axis_.min && !x_axis_.max) {
    x_axis_.min = field_->x.front();
    x_axis_.max = field_->x.back();
  }
  if (!y_axis_.min && !y_axis_.max) {
    y_axis_.min = field_->y.front();
    y_axis_.max = field_->y.back();
  }
  return *this;
}

std::vector<double> Figure::contour_levels() const {
  if (!field_ || field_->z.empty()) return {};
  const auto [lo, hi] = std::minmax_element(field_->z.begin(), field_->z.end());
  return linear_ticks(*lo, *hi, std::max(2, contour_options_.levels)).values;
}

PlotFrame Figure::frame() const {
  Extent ex, ey;
  const ScaleKind xs = x_axis_.scale, ys = y_axis_.scale;
  for (const auto& s : series_) {
    switch (s.kind) {
      case Kind::line:
      case Kind::scatter:
      case Kind::steps:
        for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
          if (scale_accepts(xs, s.x[i]) && scale_accepts(ys, s.y[i])) {
            ex.add(xs, s.x[i]);
            ey.add(ys, s.y[i]);
          }
        }
        break;
      case Kind::band:
        for (std::size_t i = 0; i < s.x.size(); ++i) {
          ex.add(xs, s.x[i]);
          if (i < s.y.size()) ey.add(ys, s.y[i]);
          if (i < s.y2.size()) ey.add(ys, s.y2[i]);
        }
        break;
      case Kind::histogram:
        for (double v : s.x) ex.add(xs, v);
        for (double v : s.y) ey.add(ys, v);
        ey.add(ys, 0.0);
        break;
      case Kind::hline: ey.add(ys, s.y.front()); break;
      case Kind::vline: ex.add(xs, s.x.front()); break;
    }
  }
  for (const auto& n : notes_) {
    ex.add(xs, n.x);
    ey.add(ys, n.y);
  }

  PlotFrame f;
  const double top = title_.empty() ? 14.0 : 40.0;
  const double bottom = x_axis_.label.empty() ? 30.0 : 50.0;
  double right = 18.0;
  if (field_) {
    Ticks levels;
    for (double l : contour_levels()) levels.labels.push_back(format_significant(l, 4));
    right = 18.0 + 14.0 + 6.0 + max_label_width(levels, kTickFontPx) + 30.0;
  }
  f.top = top;
  f.height = height_ - top - bottom;
  f.y_ticks = axis_ticks(y_axis_, ey, f.height, true);
  const double y_label_room = y_axis_.label.empty() ? 0.0 : 26.0;
  f.left = std::max(48.0, y_label_room + 12.0 + max_label_width(f.y_ticks, kTickFontPx));
  f.width = width_ - f.left - right;
  f.x_ticks = axis_ticks(x_axis_, ex, f.width, false);
  f.x = {xs, f.x_ticks.lo, f.x_ticks.hi, f.left, f.left + f.width};
  f.y = {ys, f.y_ticks.lo, f.y_ticks.hi, f.top + f.height, f.top};
  return f;
}

void Figure::draw_contour(SvgWriter& w, const PlotFrame& f) const {
  const std::vector<double> levels = contour_levels();
  if (levels.size() < 2) return;
  const std::size_t bands = levels.size() - 1;
  auto band_colour = [&](std::size_t k) { return viridis((k + 0.5) / static_cast<double>(bands)); };
  const Grid2D& g = *field_;
  // Painter's algorithm: the whole grid in the lowest band's colour, then each higher level's
  // superlevel set on top. A stroke in the fill colour hides the hairline seams between the
  // per-cell polygons that anti-aliasing would otherwise show.
  PathData base;
  base.move_to(f.x(g.x.front()), f.y(g.y.front()))
      .line_to(f.x(g.x.back()), f.y(g.y.front()))
      .line_to(f.x(g.x.back()), f.y(g.y.back()))
      .line_to(f.x(g.x.front()), f.y(g.y.back()))
      .close();
  w.leaf("path", {{"d", base.str()}, {"fill", band_colour(0)}});
  for (std::size_t k = 1; k < bands; ++k) {
    const double covered = k + 1 < bands ? levels[k + 1] : HUGE_VAL;
    PathData d;
    for (const auto& poly : superlevel_polygons(g, levels[k], covered)) {
      d.move_to(f.x(poly[0].x), f.y(poly[0].y));
      for (std::size_t p = 1; p < poly.size(); ++p) d.line_to(f.x(poly[p].x), f.y(poly[p].y));
      d.close();
    }
    if (d.empty()) continue;
    const std::string c = band_colour(k);
    w.leaf("path", {{"d", d.str()}, {"fill", c}, {"stroke", c}, {"stroke-width", "1"},
                    {"stroke-linejoin", "round"}});
  }
  if (!contour_options_.lines) return;
  PathData iso;
  for (std::size_t k = 1; k < bands; ++k) {
    for (const auto& s : contour_segments(g, levels[k])) {
      iso.move_to(f.x(s.a.x), f.y(s.a.y)).line_to(f.x(s.b.x), f.y(s.b.y));
    }
  }
  if (!iso.empty()) {
    w.leaf("path", {{"d", iso.str()}, {"fill", "none"}, {"stroke", "#000000"},
                    {"stroke-opacity", "0.35"}, {"stroke-width", "0.8"}});
  }
}

void Figure::draw_colour_bar(SvgWriter& w, const PlotFrame& f) const {
  const std::vector<double> levels = contour_levels();
  if (levels.size() < 2) return;
  const std::size_t bands = levels.size() - 1;
  const double x0 = f.left + f.width + 18.0, bar_w = 14.0;
  const AxisMap m{ScaleKind::linear, levels.front(), levels.back(), f.top + f.height, f.top};
  w.open("g", {{"class", "colour-bar"}});
  for (std::size_t k = 0; k < bands; ++k) {
    const double y1 = m(levels[k + 1]), y0 = m(levels[k]);
    w.leaf("rect", {{"x", format_px(x0)}, {"y", format_px(y1)}, {"width", format_px(bar_w)},
                    {"height", format_px(y0 - y1)},
                    {"fill", viridis((k + 0.5) / static_cast<double>(bands))}});
  }
  w.leaf("rect", {{"x", format_px(x0)}, {"y", format_px(f.top)}, {"width", format_px(bar_w)},
                  {"height", format_px(f.height)}, {"fill", "none"}, {"stroke", kInk},
                  {"stroke-width", "0.8"}});
  double label_w = 0;
  for (double l : levels) {
    const std::string s = format_significant(l, 4);
    label_w = std::max(label_w, text_width_px(s, kTickFontPx));
    w.text("text", {{"x", format_px(x0 + bar_w + 5)}, {"y", format_px(m(l))}, {"dy", "0.35em"},
                    {"font-size", format_px(kTickFontPx)}, {"fill", kMuted}},
           s);
  }
  if (!contour_options_.colour_label.empty()) {
    const double lx = x0 + bar_w + 5 + label_w + 14, ly = f.top + f.height / 2;
    w.text("text", {{"x", format_px(lx)}, {"y", format_px(ly)}, {"text-anchor", "middle"},
                    {"font-size", format_px(kLabelFontPx)}, {"fill", kInk},
                    {"transform", "rotate(90 " + format_px(lx) + " " + format_px(ly) + ")"}},
           contour_options_.colour_label);
  }
  w.close();
}

LegendPosition Figure::place_legend(const PlotFrame& f, double box_w, double box_h) const {
  // Sample every layer as pixel points (line segments at a few points each, so that a line
  // crossing a corner counts even between its vertices) and count those under each candidate box.
  std::vector<Point2> pts;
  auto ok = [&](double x, double y) { return scale_accepts(x_axis_.scale, x) && scale_accepts(y_axis_.scale, y); };
  for (const auto& s : series_) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (!ok(s.x[i], s.y[i])) continue;
      pts.push_back({f.x(s.x[i]), f.y(s.y[i])});
      if (s.kind == Kind::band && i < s.y2.size() && ok(s.x[i], s.y2[i])) pts.push_back({f.x(s.x[i]), f.y(s.y2[i])});
      const bool joined = s.kind == Kind::line || s.kind == Kind::steps || s.kind == Kind::band;
      if (joined && i + 1 < n && ok(s.x[i + 1], s.y[i + 1])) {
        for (int k = 1; k < 8; ++k) {
          const double t = k / 8.0;
          pts.push_back({f.x(s.x[i]) + t * (f.x(s.x[i + 1]) - f.x(s.x[i])),
                         f.y(s.y[i]) + t * (f.y(s.y[i + 1]) - f.y(s.y[i]))});
        }
      }
    }
  }
  if (field_) return LegendPosition::bottom_left;  // a contour fills every corner alike
  LegendPosition best = LegendPosition::top_right;
  std::size_t best_count = static_cast<std::size_t>(-1);
  for (LegendPosition p : {LegendPosition::top_right, LegendPosition::top_left, LegendPosition::bottom_right,
                           LegendPosition::bottom_left}) {
    const bool right = p == LegendPosition::top_right || p == LegendPosition::bottom_right;
    const bool top = p == LegendPosition::top_left || p == LegendPosition::top_right;
    const double x0 = right ? f.left + f.width - box_w - 8.0 : f.left + 8.0;
    const double y0 = top ? f.top + 8.0 : f.top + f.height - box_h - 8.0;
    std::size_t count = 0;
    for (const Point2& q : pts) {
      if (q.x >= x0 - 4 && q.x <= x0 + box_w + 4 && q.y >= y0 - 4 && q.y <= y0 + box_h + 4) ++count;
    }
    if (count < best_count) {
      best = p;
      best_count = count;
    }
  }
  return best;
}

void Figure::draw_legend(SvgWriter& w, const PlotFrame& f) const {
  if (legend_ == LegendPosition::hidden) return;
  std::vector<const Series*> entries;
  double text_w = 0;
  for (const auto& s : series_) {
    if (s.label.empty()) continue;
    entries.push_back(&s);
    text_w = std::max(text_w, text_width_px(s.label, kTickFontPx));
  }
  if (entries.empty()) return;
  const double row = 18.0, swatch = 24.0, pad = 7.0;
  const double box_w = pad + swatch + 6.0 + text_w + pad;
  const double box_h = pad + row * static_cast<double>(entries.size()) + pad - 4.0;
  const LegendPosition pos = legend_ == LegendPosition::automatic ? place_legend(f, box_w, box_h) : legend_;
  const bool right = pos == LegendPosition::top_right || pos == LegendPosition::bottom_right;
  const bool top = pos == LegendPosition::top_left || pos == LegendPosition::top_right;
  const double x0 = right ? f.left + f.width - box_w - 8.0 : f.left + 8.0;
  const double y0 = top ? f.top + 8.0 : f.top + f.height - box_h - 8.0;
  w.open("g", {{"class", "legend"}});
  w.leaf("rect", {{"x", format_px(x0)}, {"y", format_px(y0)}, {"width", format_px(box_w)},
                  {"height", format_px(box_h)}, {"rx", "3"}, {"fill", "#ffffff"},
                  {"fill-opacity", "0.88"}, {"stroke", "#bbbbbb"}, {"stroke-width", "0.8"}});
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const Series& s = *entries[k];
    const double cy = y0 + pad + row * (static_cast<double>(k) + 0.5) - 2.0;
    const double sx = x0 + pad;
    switch (s.kind) {
      case Kind::band:
      case Kind::histogram:
        w.leaf("rect", {{"x", format_px(sx)}, {"y", format_px(cy - 5)}, {"width", format_px(swatch)},
                        {"height", "10"}, {"fill", s.style.colour},
                        {"fill-opacity", format_fixed(std::max(s.style.opacity, 0.3), 3)}});
        break;
      case Kind::scatter:
        draw_marker(w, s.style.marker, sx + swatch / 2, cy, s.style.marker_size_px, s.style.colour,
                    s.style.hollow, s.style.opacity);
        break;
      default: {
        auto a = stroke_attrs(s.style, s.style.colour);
        PathData d;
        d.move_to(sx, cy).line_to(sx + swatch, cy);
        a.emplace_back("d", d.str());
        w.leaf("path", a);
        if (s.style.marker != Marker::none) {
          draw_marker(w, s.style.marker, sx + swatch / 2, cy, s.style.marker_size_px,
                      s.style.colour, s.style.hollow, s.style.opacity);
        }
      }
    }
    w.text("text", {{"x", format_px(sx + swatch + 6)}, {"y", format_px(cy)}, {"dy", "0.35em"},
                    {"font-size", format_px(kTickFontPx)}, {"fill", kInk}},
           s.label);
  }
  w.close();
}

bool Figure::accepts(double x, double y) const {
  return scale_accepts(x_axis_.scale, x) && scale_accepts(y_axis_.scale, y);
}

void Figure::draw_grid(SvgWriter& w, const PlotFrame& f) const {
  // Grid at the major ticks (lighter at the minor ones of log axes).
  const double bottom = f.top + f.height, right = f.left + f.width;
  PathData major, minor;
  for (double v : f.x_ticks.values) major.move_to(f.x(v), f.top).line_to(f.x(v), bottom);
  for (double v : f.y_ticks.values) major.move_to(f.left, f.y(v)).line_to(right, f.y(v));
  for (double v : f.x_ticks.minor) minor.move_to(f.x(v), f.top).line_to(f.x(v), bottom);
  for (double v : f.y_ticks.minor) minor.move_to(f.left, f.y(v)).line_to(right, f.y(v));
  w.open("g", {{"class", "grid"}, {"fill", "none"}, {"stroke-width", "1"}});
  if (!minor.empty()) w.leaf("path", {{"d", minor.str()}, {"stroke", "#f2f2f2"}});
  if (!major.empty()) w.leaf("path", {{"d", major.str()}, {"stroke", kGrid}});
  w.close();
}

void Figure::draw_histogram(SvgWriter& w, const PlotFrame& f, const Series& s) const {
  const double base = y_axis_.scale == ScaleKind::linear ? std::max(f.y.lo, 0.0) : f.y.lo;
  w.open("g", {{"fill", s.style.colour}, {"fill-opacity", format_fixed(s.style.opacity, 3)},
               {"stroke", "#ffffff"}, {"stroke-width", "0.8"}});
  for (std::size_t i = 0; i + 1 < s.x.size() && i < s.y.size(); ++i) {
    if (!accepts(s.x[i], s.y[i]) || !accepts(s.x[i + 1], base)) continue;
    const double x0 = f.x(s.x[i]), x1 = f.x(s.x[i + 1]), y0 = f.y(base), y1 = f.y(s.y[i]);
    w.leaf("rect", {{"x", format_px(x0)}, {"y", format_px(std::min(y0, y1))},
                    {"width", format_px(x1 - x0)}, {"height", format_px(std::abs(y0 - y1))}});
  }
  w.close();
}

void Figure::draw_band(SvgWriter& w, const PlotFrame& f, const Series& s) const {
  // Along lo(x), back along hi(x), closed.
  PathData d;
  bool first = true;
  auto to = [&](double x, double y) {
    if (first) d.move_to(f.x(x), f.y(y)); else d.line_to(f.x(x), f.y(y));
    first = false;
  };
  const std::size_t n = std::min({s.x.size(), s.y.size(), s.y2.size()});
  for (std::size_t i = 0; i < n; ++i) {
    if (accepts(s.x[i], s.y[i])) to(s.x[i], s.y[i]);
  }
  for (std::size_t i = n; i-- > 0;) {
    if (accepts(s.x[i], s.y2[i])) to(s.x[i], s.y2[i]);
  }
  if (d.empty()) return;
  d.close();
  w.leaf("path", {{"d", d.str()}, {"fill", s.style.colour},
                  {"fill-opacity", format_fixed(s.style.opacity, 3)}, {"stroke", "none"}});
}

void Figure::draw_polyline(SvgWriter& w, const PlotFrame& f, const Series& s) const {
  PathData d;
  bool pen_down = false;
  const std::size_t n = std::min(s.x.size(), s.y.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (!accepts(s.x[i], s.y[i])) {
      pen_down = false;  // a gap, not a jump across it
      continue;
    }
    if (!pen_down) {
      d.move_to(f.x(s.x[i]), f.y(s.y[i]));
    } else if (s.kind == Kind::steps) {
      d.line_to(f.x(s.x[i]), f.y(s.y[i - 1])).line_to(f.x(s.x[i]), f.y(s.y[i]));
    } else {
      d.line_to(f.x(s.x[i]), f.y(s.y[i]));
    }
    pen_down = true;
  }
  if (d.empty()) return;
  auto a = stroke_attrs(s.style, s.style.colour);
  a.emplace_back("d", d.str());
  w.leaf("path", a);
  if (s.style.marker == Marker::none) return;
  for (std::size_t i = 0; i < n; ++i) {
    if (accepts(s.x[i], s.y[i])) {
      draw_marker(w, s.style.marker, f.x(s.x[i]), f.y(s.y[i]), s.style.marker_size_px, s.style.colour,
                  s.style.hollow, s.style.opacity);
    }
  }
}

void Figure::draw_reference(SvgWriter& w, const PlotFrame& f, const Series& s) const {
  const bool h = s.kind == Kind::hline;
  const double v = h ? s.y.front() : s.x.front();
  if (!scale_accepts(h ? y_axis_.scale : x_axis_.scale, v)) return;
  PathData d;
  if (h) d.move_to(f.left, f.y(v)).line_to(f.left + f.width, f.y(v));
  else d.move_to(f.x(v), f.top).line_to(f.x(v), f.top + f.height);
  auto a = stroke_attrs(s.style, s.style.colour);
  a.emplace_back("d", d.str());
  w.leaf("path", a);
}

void Figure::draw_data(SvgWriter& w, const PlotFrame& f, const std::string& clip_id) const {
  w.open("g", {{"class", "data"}, {"clip-path", "url(#" + clip_id + ")"}});
  if (field_) draw_contour(w, f);
  for (Kind layer : {Kind::histogram, Kind::band, Kind::line, Kind::steps, Kind::hline, Kind::vline}) {
    for (const auto& s : series_) {
      if (s.kind != layer) continue;
      switch (s.kind) {
        case Kind::histogram: draw_histogram(w, f, s); break;
        case Kind::band: draw_band(w, f, s); break;
        case Kind::line:
        case Kind::steps: draw_polyline(w, f, s); break;
        case Kind::hline:
        case Kind::vline: draw_reference(w, f, s); break;
        case Kind::scatter: break;  // drawn unclipped, by draw_scatter
      }
    }
  }
  w.close();
}

void Figure::draw_scatter(SvgWriter& w, const PlotFrame& f) const {
  // Scatter markers are not clipped, so that a point on the edge of the axis range shows whole;
  // points whose centre lies outside the plot area are left out instead.
  const double eps = 0.01;
  auto inside = [&](double px, double py) {
    return px >= f.left - eps && px <= f.left + f.width + eps && py >= f.top - eps && py <= f.top + f.height + eps;
  };
  for (const auto& s : series_) {
    if (s.kind != Kind::scatter) continue;
    w.open("g", {{"class", "scatter"}});
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!accepts(s.x[i], s.y[i])) continue;
      const double px = f.x(s.x[i]), py = f.y(s.y[i]);
      if (!inside(px, py)) continue;
      draw_marker(w, s.style.marker, px, py, s.style.marker_size_px, s.style.colour, s.style.hollow,
                  s.style.opacity);
    }
    w.close();
  }
  for (const auto& n : notes_) {
    if (!accepts(n.x, n.y)) continue;
    w.text("text", {{"x", format_px(f.x(n.x) + 6)}, {"y", format_px(f.y(n.y) - 6)},
                    {"font-size", format_px(kTickFontPx)}, {"fill", kInk}},
           n.text);
  }
}

void Figure::draw_axes(SvgWriter& w, const PlotFrame& f) const {
  // Frame (the plot area, marked for the rendering tests), ticks, tick labels, axis titles.
  const double bottom = f.top + f.height;
  w.open("g", {{"class", "axes"}, {"fill", kMuted}, {"font-size", format_px(kTickFontPx)}});
  w.leaf("rect", {{"class", "plot-area"}, {"x", format_px(f.left)}, {"y", format_px(f.top)},
                  {"width", format_px(f.width)}, {"height", format_px(f.height)}, {"fill", "none"},
                  {"stroke", kInk}, {"stroke-width", "1"}});
  PathData ticks;
  for (double v : f.x_ticks.values) ticks.move_to(f.x(v), bottom).line_to(f.x(v), bottom + 5);
  for (double v : f.y_ticks.values) ticks.move_to(f.left - 5, f.y(v)).line_to(f.left, f.y(v));
  for (double v : f.x_ticks.minor) ticks.move_to(f.x(v), bottom).line_to(f.x(v), bottom + 3);
  for (double v : f.y_ticks.minor) ticks.move_to(f.left - 3, f.y(v)).line_to(f.left, f.y(v));
  w.leaf("path", {{"d", ticks.str()}, {"stroke", kInk}, {"stroke-width", "1"}});
  for (std::size_t k = 0; k < f.x_ticks.values.size(); ++k) {
    w.text("text", {{"x", format_px(f.x(f.x_ticks.values[k]))}, {"y", format_px(bottom + 18)},
                    {"text-anchor", "middle"}},
           f.x_ticks.labels[k]);
  }
  for (std::size_t k = 0; k < f.y_ticks.values.size(); ++k) {
    w.text("text", {{"x", format_px(f.left - 8)}, {"y", format_px(f.y(f.y_ticks.values[k]))},
                    {"dy", "0.35em"}, {"text-anchor", "end"}},
           f.y_ticks.labels[k]);
  }
  if (!x_axis_.label.empty()) {
    w.text("text", {{"x", format_px(f.left + f.width / 2)}, {"y", format_px(height_ - 10)},
                    {"text-anchor", "middle"}, {"font-size", format_px(kLabelFontPx)}, {"fill", kInk}},
           x_axis_.label);
  }
  if (!y_axis_.label.empty()) {
    const double lx = 17, ly = f.top + f.height / 2;
    w.text("text", {{"x", format_px(lx)}, {"y", format_px(ly)}, {"text-anchor", "middle"},
                    {"font-size", format_px(kLabelFontPx)}, {"fill", kInk},
                    {"transform", "rotate(-90 " + format_px(lx) + " " + format_px(ly) + ")"}},
           y_axis_.label);
  }
  w.close();
}

std::string Figure::svg(std::string_view id) const {
  const PlotFrame f = frame();
  const std::string sid(id);
  SvgWriter w(width_, height_, {{"font-family", kFontFamily}, {"role", "img"},
                                {"aria-labelledby", sid + "-title"}, {"class", "bpm-figure"}});
  w.text("title", {{"id", sid + "-title"}}, title_);
  w.open("defs");
  w.open("clipPath", {{"id", sid + "-clip"}});
  w.leaf("rect", {{"x", format_px(f.left)}, {"y", format_px(f.top)}, {"width", format_px(f.width)},
                  {"height", format_px(f.height)}});
  w.close();
  w.close();
  w.leaf("rect", {{"width", format_px(width_)}, {"height", format_px(height_)}, {"fill", "#ffffff"}});
  draw_grid(w, f);
  draw_data(w, f, sid + "-clip");
  draw_scatter(w, f);
  draw_axes(w, f);
  if (!title_.empty()) {
    w.text("text", {{"x", format_px(f.left + f.width / 2)}, {"y", "24"}, {"text-anchor", "middle"},
                    {"font-size", format_px(kTitleFontPx)}, {"font-weight", "bold"}, {"fill", kInk}},
           title_);
  }
  if (field_) draw_colour_bar(w, f);
  draw_legend(w, f);
  return w.finish();
}

}  // namespace bpmcal::reports
