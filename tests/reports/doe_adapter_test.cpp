#include <catch2/catch.hpp>
#include <cmath>

#include "doe/analysis.hpp"
#include "doe/central_composite.hpp"
#include "doe/fractional_factorial.hpp"
#include "reports/doe_adapter.hpp"
#include "reports/doe_section.hpp"
#include "tests/reports/xml_check.hpp"

using namespace bpmcal;
using namespace bpmcal::reports;

TEST_CASE("a 2^3 analysis becomes a DoE view with the effects of a known model") {
  // y = 10 + 3 A - 2 B + 1.5 AB exactly: effects (2 beta) A = 6, B = -4, AB = 3, the rest 0.
  const doe::Design d = doe::full_factorial(3);
  Eigen::VectorXd y(d.runs());
  for (int i = 0; i < d.runs(); ++i) {
    const double A = d.coded(i, 0), B = d.coded(i, 1), C = d.coded(i, 2);
    // A tiny deterministic disturbance so that Lenth's PSE is not zero.
    y(i) = 10 + 3 * A - 2 * B + 1.5 * A * B + 0.01 * std::sin(1.0 + i) * (1 + C);
  }
  const doe::AnalysisResult a = doe::analyze(d, y, "strength_MPa", {});
  const std::vector<doe::Factor> factors = {{"kn", 1e9, 1e11, "Pa/m", doe::Scale::log, 2},
                                            {"sigma_c", 5e6, 50e6, "Pa", doe::Scale::linear, 2},
                                            {"mu", 0.2, 0.8, "", doe::Scale::linear, 2}};
  const DoeView v = doe_view(a, d, factors, "MPa");
  auto effect = [&](const std::string& term) {
    for (const auto& e : v.effects) {
      if (e.term == term) return e.effect;
    }
    return std::nan("");
  };
  CHECK(effect("A") == Approx(6.0).margin(0.05));
  CHECK(effect("B") == Approx(-4.0).margin(0.05));
  CHECK(effect("AB") == Approx(3.0).margin(0.05));
  CHECK(std::abs(effect("C")) < 0.05);
  REQUIRE(v.factors.size() == 3);
  CHECK(v.factors[0].name == "kn");
  CHECK(v.factors[0].scale == "log");
  CHECK(v.main_effects.size() == 3);
  // Main-effect means of A at -1 and +1 differ by the A effect.
  CHECK(v.main_effects[0].means.back() - v.main_effects[0].means.front() == Approx(6.0).margin(0.05));
  REQUIRE_FALSE(v.interactions.empty());
  CHECK(v.interactions.front().factor_a + v.interactions.front().factor_b == "AB");  // the strongest
  REQUIRE(v.surface);
  CHECK(v.surface->factor_x == "A");
  CHECK(v.surface->factor_y == "B");
  // Planar-with-twist model: the largest prediction over [-1, 1]^2 is at A = +1, B = -1:
  // 10 + 3 + 2 - 1.5 = 13.5.
  CHECK(*v.surface->opt_x == Approx(1.0));
  CHECK(*v.surface->opt_y == Approx(-1.0));
  CHECK(*v.surface->opt_value == Approx(13.5).margin(0.05));

  HtmlReport r("doe");
  add_doe_sections(r, v);
  const auto check = test::check_xml(r.html(), true);
  INFO(check.error.value_or(""));
  REQUIRE_FALSE(check.error);
  CHECK(r.figure_count() >= 5);  // Pareto, half-normal, main effects, >= 1 interaction, surface
}

TEST_CASE("a central composite analysis puts the surface's optimum at the known stationary point") {
  doe::CcdOptions o;
  o.center = 3;
  const doe::Design d = doe::central_composite(2, o);
  Eigen::VectorXd y(d.runs());
  // A concave quadratic with its maximum at (0.3, -0.2): value 80.
  for (int i = 0; i < d.runs(); ++i) {
    const double x1 = d.coded(i, 0), x2 = d.coded(i, 1);
    y(i) = 80 - 12 * (x1 - 0.3) * (x1 - 0.3) - 7 * (x2 + 0.2) * (x2 + 0.2) + 0.001 * std::cos(3.0 * i);
  }
  const doe::AnalysisResult a = doe::analyze(d, y, "mean strength", {});
  const DoeView v = doe_view(a, d, {}, "MPa");
  REQUIRE(v.surface);
  REQUIRE(v.surface->opt_x);
  CHECK(*v.surface->opt_x == Approx(0.3).margin(1e-3));
  CHECK(*v.surface->opt_y == Approx(-0.2).margin(1e-3));
  CHECK(*v.surface->opt_value == Approx(80.0).margin(1e-2));
  CHECK(v.surface->nature.find("maximum") != std::string::npos);
  // Rotatable CCD: axial points at alpha = sqrt(2), so the surface spans that far.
  CHECK(v.surface->grid.x.back() == Approx(std::sqrt(2.0)).epsilon(1e-6));
  // The Pareto scale is t when the residual has degrees of freedom.
  CHECK(v.basis == "t");
  CHECK(v.ref_individual > 1.9);
  const Figure f = surface_figure(v);
  const auto check = test::check_xml(f.svg("s"));
  REQUIRE_FALSE(check.error);
  // The star is drawn at the stationary point's pixel.
  const PlotFrame fr = f.frame();
  bool star = false;
  for (const auto& p : test::elements_named(f.svg("s"), "path")) {
    const std::string d_attr = test::attr(p, "d");
    if (test::attr(p, "stroke") != "#000000" || d_attr.empty() || d_attr.back() != 'Z') continue;
    // First vertex of the star: the top point, 1.6 r above the centre.
    const double x0 = std::stod(d_attr.substr(1, d_attr.find(',') - 1));
    star = star || std::abs(x0 - fr.x(0.3)) < 0.2;
  }
  CHECK(star);
}
