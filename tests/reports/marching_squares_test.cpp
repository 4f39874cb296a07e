#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "reports/figure.hpp"
#include "reports/marching_squares.hpp"
#include "tests/reports/xml_check.hpp"

using namespace bpmcal::reports;

namespace {

// f(x, y) = R^2 - x^2 - y^2 on [-1, 1]^2 with n x n nodes: its zero contour is the circle of
// radius R and its superlevel set {f >= 0} the disc.
Grid2D cone_field(int n, double R) {
  Grid2D g;
  for (int i = 0; i < n; ++i) g.x.push_back(-1.0 + 2.0 * i / (n - 1));
  g.y = g.x;
  for (double y : g.y) {
    for (double x : g.x) g.z.push_back(R * R - x * x - y * y);
  }
  return g;
}

double max_radius_error(const std::vector<Segment2>& segs, double R) {
  double err = 0;
  for (const auto& s : segs) {
    for (const Point2& p : {s.a, s.b}) err = std::max(err, std::abs(std::hypot(p.x, p.y) - R));
  }
  return err;
}

}  // namespace

TEST_CASE("marching squares traces a circle at the right radius") {
  // 0.71: no grid node lies exactly on the circle (a node on it would be shared by four cells).
  const double R = 0.71;
  const int n = 41;
  const double h = 2.0 / (n - 1);
  const Grid2D g = cone_field(n, R);
  REQUIRE(g.valid());
  const auto segs = contour_segments(g, 0.0);
  // The circle crosses about 4 * 2R / h cell columns and rows: that many segments, give or take.
  CHECK(segs.size() > static_cast<std::size_t>(4 * 2 * R / h * 0.9));
  // Crossings come from linear interpolation of a quadratic along an edge: the error in the
  // crossing is O(h^2 / R); h^2 / R bounds it with margin.
  CHECK(max_radius_error(segs, R) < h * h / R);
  // Every segment end is shared by exactly one other segment: the contour is closed.
  std::map<std::pair<long, long>, int> ends;
  for (const auto& s : segs) {
    for (const Point2& p : {s.a, s.b}) ++ends[{std::lround(p.x * 1e9), std::lround(p.y * 1e9)}];
  }
  for (const auto& [key, count] : ends) CHECK(count == 2);
}

TEST_CASE("marching squares converges at second order") {
  const double R = 0.7;
  const double e1 = max_radius_error(contour_segments(cone_field(21, R), 0.0), R);
  const double e2 = max_radius_error(contour_segments(cone_field(41, R), 0.0), R);
  // Halving h divides the error by about 4; allow 3 for the irregular cut pattern.
  CHECK(e2 < e1 / 3.0);
}

TEST_CASE("superlevel polygons fill the disc with the right area") {
  const double R = 0.7;
  const int n = 81;
  const double h = 2.0 / (n - 1);
  double area = 0;
  for (const auto& poly : superlevel_polygons(cone_field(n, R), 0.0)) {
    const double a = polygon_area(poly);
    CHECK(a >= 0);  // counter-clockwise (zero where a node lies exactly on the circle)
    area += a;
  }
  // The polygonal disc is inscribed to O(h^2): the area error is below the perimeter times h^2/R.
  CHECK(area == Approx(std::numbers::pi * R * R).margin(2 * std::numbers::pi * R * h * h / R));
  // Cells fully above a higher level can be left out (painted over), never cells below it.
  const auto all = superlevel_polygons(cone_field(n, R), 0.0);
  const auto thin = superlevel_polygons(cone_field(n, R), 0.0, 0.2);
  CHECK(thin.size() < all.size());
}

TEST_CASE("a saddle cell is resolved by its centre value, lines and fills agreeing") {
  // Corners: (0,0)=1, (1,0)=-1, (1,1)=1, (0,1)=-1: a saddle; centre mean 0.
  Grid2D g{{0.0, 1.0}, {0.0, 1.0}, {1.0, -1.0, -1.0, 1.0}};
  // Level 0.5 > centre 0: the two high corners stay apart -> two triangles, two segments.
  CHECK(superlevel_polygons(g, 0.5).size() == 2);
  CHECK(contour_segments(g, 0.5).size() == 2);
  // Level -0.5 <= centre: joined -> one hexagon, and still two segments (cutting the low corners).
  const auto polys = superlevel_polygons(g, -0.5);
  REQUIRE(polys.size() == 1);
  CHECK(polys[0].size() == 6);
  CHECK(contour_segments(g, -0.5).size() == 2);
  // Triangle areas: each corner triangle has legs 0.25 -> area 1/32.
  double a = 0;
  for (const auto& p : superlevel_polygons(g, 0.5)) a += polygon_area(p);
  CHECK(a == Approx(2.0 / 32.0));
}

TEST_CASE("a filled contour figure with an optimum marker is well formed") {
  Grid2D g = cone_field(31, 0.7);
  Figure f("Response surface", {"Factor A (coded)"}, {"Factor B (coded)"});
  f.contour(g, {.levels = 8, .colour_label = "Response (MPa)"});
  f.scatter("optimum", {0.0}, {0.0}, {.colour = "#ffffff", .marker = Marker::star, .marker_size_px = 7});
  const std::string svg = f.svg("c");
  const auto check = test::check_xml(svg);
  INFO(check.error.value_or(""));
  REQUIRE_FALSE(check.error);
  CHECK(svg.find("Response (MPa)") != std::string::npos);
  // The axes fit the grid exactly.
  const PlotFrame fr = f.frame();
  CHECK(fr.x.lo == -1.0);
  CHECK(fr.x.hi == 1.0);
  // The optimum star is centred on the plot (0, 0) -> the middle of the frame.
  CHECK(fr.x(0.0) == Approx(fr.left + fr.width / 2));
}
