#include <catch2/catch.hpp>

#include "reports/bar_chart.hpp"
#include "tests/reports/xml_check.hpp"

using namespace bpmcal::reports;

TEST_CASE("horizontal Pareto bars: lengths proportional to values, references placed") {
  BarChart b("Pareto", "|t| (–)");
  b.bar("A", 8.0).bar("AB", 4.0).bar("C & D", 1.0);
  b.reference(2.0, "ME").reference(5.0, "SME");
  const std::string svg = b.svg("p");
  const auto check = test::check_xml(svg);
  INFO(check.error.value_or(""));
  REQUIRE_FALSE(check.error);
  CHECK(svg.find("C &amp; D") != std::string::npos);
  const auto rects = test::elements_named(svg, "rect");
  std::vector<double> widths, ys;
  for (auto& r : rects) {
    if (test::attr(r, "fill") == "#0072b2") {
      widths.push_back(std::stod(test::attr(r, "width")));
      ys.push_back(std::stod(test::attr(r, "y")));
    }
  }
  REQUIRE(widths.size() == 3);
  CHECK(widths[0] / widths[1] == Approx(2.0).epsilon(1e-3));
  CHECK(widths[0] / widths[2] == Approx(8.0).epsilon(1e-2));
  CHECK(ys[0] < ys[1]);  // first bar on top
  CHECK(b.value_px(4.0) - b.value_px(0.0) == Approx(widths[1]).margin(0.01));
  CHECK(svg.find("ME = 2") != std::string::npos);
  CHECK(svg.find("SME = 5") != std::string::npos);
}
