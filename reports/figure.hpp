#pragma once
// Figure: an x–y chart with a title, two labelled axes (linear, log10 or Weibull probability),
// and any mix of line, scatter, staircase, band, histogram, reference-line, annotation and
// filled-contour layers, with a legend.
//
//   Figure f("Weibull plot", {"Strength σ (MPa)", ScaleKind::log10},
//            {"Failure probability F (%)", ScaleKind::weibull});
//   f.band("95 % confidence", x, F_lo, F_hi, {.colour = "#0072b2", .opacity = 0.18});
//   f.line("ML fit", x, F_fit, {.colour = "#0072b2"});
//   f.scatter("broken", sigma, F_rank);
//   std::string svg = f.svg("fig1");
//
// Values are given in data units (F as a probability on a Weibull axis); the axes transform
// them. Points outside an axis's domain (v <= 0 on log10, F outside (0, 1)) are dropped. Axis
// ranges come from the data, widened to nice ticks (nice_ticks.hpp), unless fixed in Axis.
// Layers are drawn in a fixed order whatever the call order: contour fills, histograms, bands,
// lines and steps, reference lines (all clipped to the plot area), then scatter markers (not
// clipped, so a point on the edge shows whole; points outside the area are left out) and
// annotations.
#include <optional>
#include <string>
#include <vector>

#include "reports/axis_scale.hpp"
#include "reports/marching_squares.hpp"
#include "reports/nice_ticks.hpp"
#include "reports/plot.hpp"

namespace bpmcal::reports {

struct Axis {
  std::string label{};               // with its unit: "Height D (mm)"
  ScaleKind scale = ScaleKind::linear;
  std::optional<double> min{}, max{};  // fixed range in data units; unset = from the data
  bool include_zero = false;         // linear axes: extend the data range to 0
};

// automatic: the inside corner whose legend box covers the fewest data points (ties in the order
// top right, top left, bottom right, bottom left).
enum class LegendPosition { automatic, top_left, top_right, bottom_left, bottom_right, hidden };

struct ContourOptions {
  int levels = 10;             // about this many bands (nice values of the field)
  std::string colour_label{};  // colour bar title with unit: "Mean strength (MPa)"
  bool lines = true;           // thin iso-lines over the fills
};

// Where the plot area lies and how data map to it, after autoscaling. Exposed for tests and for
// callers that place their own marks.
struct PlotFrame {
  double left = 0, top = 0, width = 0, height = 0;  // plot area in px
  AxisMap x, y;
  Ticks x_ticks, y_ticks;
};

class Figure : public Plot {
public:
  Figure(std::string title, Axis x, Axis y);

  Figure& size(double width_px, double height_px);
  Figure& legend(LegendPosition position);

  Figure& line(std::string label, std::vector<double> x, std::vector<double> y, Style style = {});
  Figure& scatter(std::string label, std::vector<double> x, std::vector<double> y, Style style = {});
  // Staircase through the points: horizontal to the next x, then vertical (an empirical CDF).
  Figure& steps(std::string label, std::vector<double> x, std::vector<double> y, Style style = {});
  // Filled region between lo(x) and hi(x), e.g. a confidence band.
  Figure& band(std::string label, std::vector<double> x, std::vector<double> lo,
               std::vector<double> hi, Style style = {});
  // Bars over bins: edges has counts.size() + 1 increasing values.
  Figure& histogram(std::string label, std::vector<double> edges, std::vector<double> counts,
                    Style style = {});
  // Full-width or full-height reference lines.
  Figure& hline(double y, std::string label, Style style = {});
  Figure& vline(double x, std::string label, Style style = {});
  // A short text next to the data point (x, y).
  Figure& annotate(double x, double y, std::string text);
  // Filled contours of a field on a grid (x, y in data units). One contour layer per figure.
  Figure& contour(Grid2D field, ContourOptions options = {});

  const std::string& title() const override { return title_; }
  PlotFrame frame() const;
  std::string svg(std::string_view id) const override;

private:
  enum class Kind { line, scatter, steps, band, histogram, hline, vline };
  struct Series {
    Kind kind;
    std::string label;
    std::vector<double> x, y, y2;
    Style style;
  };
  struct Note {
    double x, y;
    std::string text;
  };

  Figure& add(Kind kind, std::string label, std::vector<double> x, std::vector<double> y,
              std::vector<double> y2, Style style);
  // The parts of svg(), in drawing order.
  bool accepts(double x, double y) const;  // both values in their axes' domains
  void draw_grid(SvgWriter& w, const PlotFrame& f) const;
  void draw_data(SvgWriter& w, const PlotFrame& f, const std::string& clip_id) const;
  void draw_histogram(SvgWriter& w, const PlotFrame& f, const Series& s) const;
  void draw_band(SvgWriter& w, const PlotFrame& f, const Series& s) const;
  void draw_polyline(SvgWriter& w, const PlotFrame& f, const Series& s) const;  // line and steps
  void draw_reference(SvgWriter& w, const PlotFrame& f, const Series& s) const;  // hline, vline
  void draw_scatter(SvgWriter& w, const PlotFrame& f) const;  // markers and annotations, unclipped
  void draw_axes(SvgWriter& w, const PlotFrame& f) const;
  void draw_contour(SvgWriter& w, const PlotFrame& f) const;
  void draw_legend(SvgWriter& w, const PlotFrame& f) const;
  LegendPosition place_legend(const PlotFrame& f, double box_w, double box_h) const;
  void draw_colour_bar(SvgWriter& w, const PlotFrame& f) const;
  std::vector<double> contour_levels() const;

  std::string title_;
  Axis x_axis_, y_axis_;
  double width_ = 640, height_ = 400;
  LegendPosition legend_ = LegendPosition::automatic;
  std::vector<Series> series_;
  std::vector<Note> notes_;
  std::optional<Grid2D> field_;
  ContourOptions contour_options_;
  int next_colour_ = 0;
};

}  // namespace bpmcal::reports
