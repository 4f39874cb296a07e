#include <catch2/catch.hpp>
#include <cmath>

#include "reports/figure.hpp"
#include "tests/reports/xml_check.hpp"

using namespace bpmcal::reports;

namespace {

struct Px {
  double x, y;
};

std::vector<Px> circles(const std::string& svg) {
  std::vector<Px> out;
  for (auto& a : test::elements_named(svg, "circle")) out.push_back({std::stod(test::attr(a, "cx")), std::stod(test::attr(a, "cy"))});
  return out;
}

}  // namespace

// Coordinates are written with two decimals, so a pixel position is exact to 0.005 px.
constexpr double kPxTol = 0.006;

TEST_CASE("a point lands at its pixel on linear axes") {
  Figure f("linear", {"x (m)", ScaleKind::linear, 0.0, 10.0}, {"y (N)", ScaleKind::linear, 0.0, 100.0});
  f.scatter("", {2.5}, {40.0});
  const PlotFrame fr = f.frame();
  const std::string svg = f.svg("t");
  REQUIRE_FALSE(test::check_xml(svg).error);
  const auto c = circles(svg);
  REQUIRE(c.size() == 1);
  // A quarter of the way across, 40 % of the way up from the bottom edge.
  CHECK(c[0].x == Approx(fr.left + 0.25 * fr.width).margin(kPxTol));
  CHECK(c[0].y == Approx(fr.top + fr.height - 0.40 * fr.height).margin(kPxTol));
}

TEST_CASE("a point lands at its pixel on a log10 axis") {
  Figure f("log", {"x", ScaleKind::log10, 1.0, 1000.0}, {"y", ScaleKind::log10, 0.1, 10.0});
  f.scatter("", {10.0, 1000.0}, {1.0, 0.1});
  const PlotFrame fr = f.frame();
  const auto c = circles(f.svg("t"));
  REQUIRE(c.size() == 2);
  // 10 is one of three decades across; 1 is half way up 0.1..10.
  CHECK(c[0].x == Approx(fr.left + fr.width / 3.0).margin(kPxTol));
  CHECK(c[0].y == Approx(fr.top + fr.height / 2.0).margin(kPxTol));
  CHECK(c[1].x == Approx(fr.left + fr.width).margin(kPxTol));
  CHECK(c[1].y == Approx(fr.top + fr.height).margin(kPxTol));
}

TEST_CASE("a point lands at its pixel on a Weibull-probability axis") {
  Figure f("weibull", {"sigma (MPa)", ScaleKind::log10, 1.0, 100.0},
           {"F (%)", ScaleKind::weibull, 0.01, 0.99});
  // F = 1 - exp(-1) = 63.2 % is where ln(-ln(1-F)) = 0.
  const double F = 1.0 - std::exp(-1.0);
  f.scatter("", {10.0}, {F});
  const PlotFrame fr = f.frame();
  const auto c = circles(f.svg("t"));
  REQUIRE(c.size() == 1);
  const double t_lo = std::log(-std::log(1.0 - 0.01)), t_hi = std::log(-std::log(1.0 - 0.99));
  CHECK(c[0].x == Approx(fr.left + fr.width / 2.0).margin(kPxTol));
  CHECK(c[0].y == Approx(fr.top + fr.height * (1.0 - (0.0 - t_lo) / (t_hi - t_lo))).margin(kPxTol));
}

TEST_CASE("a two-parameter Weibull CDF is a straight line on Weibull paper with slope m") {
  // ln(-ln(1-F)) = m ln(x / x0): on log10 x and Weibull y axes the points are collinear, and the
  // slope in (ln x, ln(-ln(1-F))) units is the modulus m.
  const double m = 2.5, x0 = 14.0;
  std::vector<double> xs, Fs;
  for (double x = 3.0; x <= 30.0; x *= 1.25) {
    xs.push_back(x);
    Fs.push_back(1.0 - std::exp(-std::pow(x / x0, m)));
  }
  Figure f("w", {"x", ScaleKind::log10}, {"F", ScaleKind::weibull});
  f.scatter("", xs, Fs);
  const PlotFrame fr = f.frame();
  const auto c = circles(f.svg("t"));
  REQUIRE(c.size() == xs.size());
  // px per unit of ln x and of ln(-ln(1-F)) from the frame's ends.
  const double kx = fr.width / (std::log(fr.x.hi) - std::log(fr.x.lo));
  const double ky = fr.height / (std::log(-std::log1p(-fr.y.hi)) - std::log(-std::log1p(-fr.y.lo)));
  for (std::size_t k = 1; k < c.size(); ++k) {
    const double slope = -(c[k].y - c[0].y) / ky / ((c[k].x - c[0].x) / kx);
    CHECK(slope == Approx(m).epsilon(2e-3));  // 0.005 px rounding over >= 20 px
  }
}

TEST_CASE("autoscaled axes cover the data with nice ends and drop points outside the domain") {
  Figure f("auto", {"x"}, {"y", ScaleKind::log10});
  f.line("", {0.3, 1.0, 7.2}, {5.0, -1.0, 480.0});  // -1 cannot be drawn on a log axis
  const PlotFrame fr = f.frame();
  CHECK(fr.x.lo <= 0.3);
  CHECK(fr.x.hi >= 7.2);
  CHECK(fr.y.lo <= 5.0);
  CHECK(fr.y.hi >= 480.0);
  const std::string svg = f.svg("a");
  REQUIRE_FALSE(test::check_xml(svg).error);
  // The line is split at the invalid point: two sub-paths, the first a lone move.
  const auto paths = test::elements_named(svg, "path");
  bool found = false;
  for (auto& p : paths) {
    if (test::attr(p, "stroke") == "#0072b2") {
      found = true;
      const std::string d = test::attr(p, "d");
      CHECK(std::count(d.begin(), d.end(), 'M') == 2);
    }
  }
  CHECK(found);
}

TEST_CASE("every layer kind renders into one well-formed SVG with a legend") {
  Figure f("All <layers> & more", {"Height D (mm)"}, {"Force F (kN)"});
  f.band("band", {0, 1, 2}, {0, 1, 2}, {1, 2, 3});
  f.line("line", {0, 1, 2}, {0.5, 1.5, 2.5}, {.marker = Marker::square});
  f.steps("steps", {0, 1, 2}, {0, 1, 2});
  f.scatter("scatter", {0.5}, {1.0}, {.marker = Marker::triangle, .hollow = true});
  f.histogram("hist", {0, 1, 2}, {2, 3});
  f.hline(2.0, "h ref");
  f.vline(1.5, "v ref");
  f.annotate(1.0, 1.0, "note <1>");
  const std::string svg = f.svg("all");
  const auto check = test::check_xml(svg);
  INFO(check.error.value_or(""));
  REQUIRE_FALSE(check.error);
  CHECK(svg.find("All &lt;layers&gt; &amp; more") != std::string::npos);
  for (const char* label : {"band", "line", "steps", "scatter", "hist", "h ref", "v ref"}) {
    CHECK(std::find(check.texts.begin(), check.texts.end(), std::string(label)) != check.texts.end());
  }
  CHECK(check.elements.at("clipPath") == 1);
  // Same figure, same bytes.
  CHECK(f.svg("all") == svg);
}

TEST_CASE("a staircase goes horizontally first, then vertically") {
  Figure f("s", {"x", ScaleKind::linear, 0.0, 2.0}, {"y", ScaleKind::linear, 0.0, 2.0});
  f.steps("", {0.0, 1.0, 2.0}, {0.0, 1.0, 2.0}, {.colour = "#123456"});
  const PlotFrame fr = f.frame();
  for (auto& p : test::elements_named(f.svg("s"), "path")) {
    if (test::attr(p, "stroke") != "#123456") continue;
    // (0,0) -> (1,0) -> (1,1) -> (2,1) -> (2,2): five vertices.
    const std::string d = test::attr(p, "d");
    CHECK(std::count(d.begin(), d.end(), 'L') == 4);
    const double x1 = fr.x(1.0), y0 = fr.y(0.0);
    char buf[64];
    std::snprintf(buf, sizeof buf, "L%g,%g", std::round(x1 * 100) / 100, std::round(y0 * 100) / 100);
    CHECK(d.find(buf) != std::string::npos);
  }
}

TEST_CASE("an automatic legend takes the emptiest corner") {
  // Points crowd the top right and the bottom left; the top left is empty.
  std::vector<double> x, y;
  for (int i = 0; i < 20; ++i) {
    x.push_back(9.0 + 0.05 * i);
    y.push_back(9.0 + 0.04 * i);
    x.push_back(0.1 + 0.05 * i);
    y.push_back(0.2 + 0.03 * i);
    x.push_back(9.0 + 0.05 * i);
    y.push_back(0.1 + 0.04 * i);
  }
  Figure f("legend", {"x", ScaleKind::linear, 0.0, 10.0}, {"y", ScaleKind::linear, 0.0, 10.0});
  f.scatter("crowd", x, y);
  const PlotFrame fr = f.frame();
  const std::string svg = f.svg("l");
  bool found = false;
  for (const auto& r : test::elements_named(svg, "rect")) {
    if (test::attr(r, "stroke") != "#bbbbbb") continue;  // the legend box
    found = true;
    CHECK(std::stod(test::attr(r, "x")) < fr.left + fr.width / 2);  // left half
    CHECK(std::stod(test::attr(r, "y")) < fr.top + fr.height / 2);  // top half
  }
  CHECK(found);
}
