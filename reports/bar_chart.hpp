#pragma once
// BarChart: horizontal bars, one per category, first category on top, on a linear value axis,
// with vertical reference lines. Built for the Pareto chart of standardised effects (bars sorted
// by |t| by the caller, Lenth's margin of error ME and simultaneous margin SME as reference
// lines; Lenth 1989), and usable for any ranked quantity.
#include <string>
#include <vector>

#include "reports/plot.hpp"

namespace bpmcal::reports {

class BarChart : public Plot {
public:
  // value_label: the value axis title with its unit ("|t| (standardised effect, –)").
  BarChart(std::string title, std::string value_label);

  BarChart& size(double width_px, double height_px);
  // colour empty: the first palette colour.
  BarChart& bar(std::string category, double value, std::string colour = {});
  BarChart& reference(double value, std::string label, Style style = {});

  const std::string& title() const override { return title_; }
  std::string svg(std::string_view id) const override;

  // Geometry for tests: x pixel of a value, and the vertical centre of the k-th bar.
  double value_px(double value) const;
  double bar_centre_px(std::size_t k) const;

private:
  struct Bar {
    std::string category;
    double value;
    std::string colour;
  };
  struct Reference {
    double value;
    std::string label;
    Style style;
  };
  struct Layout;
  Layout layout() const;
  void draw_bars(SvgWriter& w, const Layout& l, double zero_px) const;
  void draw_references(SvgWriter& w, const Layout& l) const;

  std::string title_, value_label_;
  double width_ = 640, height_ = 0;  // height 0: 26 px per bar plus the margins
  std::vector<Bar> bars_;
  std::vector<Reference> refs_;
};

}  // namespace bpmcal::reports
