// Effects, ANOVA, Lenth's method and response surfaces against published textbook examples.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>

#include "doe/analysis.hpp"
#include "doe/blocking.hpp"
#include "doe/central_composite.hpp"
#include "doe/desirability.hpp"
#include "doe/fractional_factorial.hpp"
#include "doe/plackett_burman.hpp"

using namespace bpmcal::doe;

namespace {

std::map<std::string, double> effects_of(const AnalysisResult& a) {
  std::map<std::string, double> m;
  for (const auto& e : a.effects) m[e.term] = e.effect;
  return m;
}

const AnovaRow& row(const Anova& t, const std::string& s) {
  for (const auto& r : t.rows)
    if (r.source == s) return r;
  FAIL("no ANOVA row " << s);
  return t.rows.front();
}

// Montgomery, Design and Analysis of Experiments, 8th ed., Example 6.2 (filtration rate of a
// chemical product, 2^4 unreplicated), responses in standard order (1), a, b, ab, ..., abcd.
Eigen::VectorXd filtration() {
  Eigen::VectorXd y(16);
  y << 45, 71, 48, 65, 68, 60, 80, 65, 43, 100, 45, 104, 75, 86, 70, 96;
  return y;
}

}  // namespace

TEST_CASE("2^4 filtration rate: effects, Lenth margins", "[analysis]") {
  const Design d = full_factorial(4);
  const AnalysisResult a = analyze(d, filtration(), "rate_gal_per_h", {});
  REQUIRE(a.two_level);
  REQUIRE(a.fit.df_error == 0);
  // Montgomery Table 6.12 (effect estimates).
  const std::map<std::string, double> published = {
      {"A", 21.625}, {"B", 3.125},   {"C", 9.875},    {"D", 14.625},  {"AB", 0.125},
      {"AC", -18.125}, {"AD", 16.625}, {"BC", 2.375}, {"BD", -0.375}, {"CD", -1.125},
      {"ABC", 1.875}, {"ABD", 4.125}, {"ACD", -1.625}, {"BCD", -2.625}, {"ABCD", 1.375}};
  const auto e = effects_of(a);
  REQUIRE(e.size() == 15);
  for (const auto& [t, v] : published) {
    CAPTURE(t);
    CHECK(e.at(t) == Approx(v).margin(1e-9));
  }
  // Lenth (1989) on these effects, by hand: median |c| = 2.625, s0 = 3.9375; trimming at
  // 2.5 s0 = 9.84 leaves ten effects with median 1.75, PSE = 2.625; d = 5,
  // ME = t_{0.975,5} PSE = 2.571 * 2.625 = 6.75; SME = t_{0.99829,5} PSE = 13.70
  // (Montgomery section 6.5 prints PSE = 2.625, ME = 6.75, SME = 13.70).
  REQUIRE(a.lenth);
  CHECK(a.lenth->s0 == Approx(3.9375));
  CHECK(a.lenth->pse == Approx(2.625));
  CHECK(a.lenth->d == Approx(5.0));
  CHECK(a.lenth->me == Approx(6.75).margin(0.005));
  CHECK(a.lenth->sme == Approx(13.70).margin(0.01));
  // Pareto order: A, AC, AD, D, C are the five active effects.
  std::vector<std::string> top;
  for (std::size_t i = 0; i < 5; ++i) top.push_back(a.effects[a.pareto[i]].term);
  CHECK(top == std::vector<std::string>{"A", "AC", "AD", "D", "C"});
  // Half-normal plot: largest |effect| at Phi^-1(0.5 + 0.5 * 14.5/15).
  REQUIRE(a.half_normal.size() == 15);
  CHECK(a.half_normal.back().term == "A");
  CHECK(a.half_normal.back().quantile == Approx(2.1280).margin(1e-3));
  // Main-effect plot data: mean rate at A- and A+ differ by the A effect.
  CHECK(a.main_effects[0].means[1] - a.main_effects[0].means[0] == Approx(21.625));
}

TEST_CASE("2^4 filtration rate: ANOVA of the reduced model", "[analysis][anova]") {
  // Montgomery Table 6.13: A, C, D, AC, AD with 10 error df.
  const Design d = full_factorial(4);
  FitRequest r;
  r.coded = d.coded;
  r.y = filtration();
  const int k = 4;
  r.terms = {main_effect(k, 0), main_effect(k, 2), main_effect(k, 3), interaction(k, 0, 2), interaction(k, 0, 3)};
  const LinearFit f = fit_linear_model(r);
  const Anova t = anova(f, d.coded, {});
  CHECK(row(t, "A").ss == Approx(1870.5625));
  CHECK(row(t, "C").ss == Approx(390.0625));
  CHECK(row(t, "D").ss == Approx(855.5625));
  CHECK(row(t, "AC").ss == Approx(1314.0625));
  CHECK(row(t, "AD").ss == Approx(1105.5625));
  CHECK(row(t, "Residual error").ss == Approx(195.1250));
  CHECK(row(t, "Residual error").df == 10);
  CHECK(row(t, "Total").ss == Approx(5730.9375));
  CHECK(row(t, "A").f == Approx(95.86).margin(0.01));
  CHECK(row(t, "C").f == Approx(19.99).margin(0.01));
  CHECK(row(t, "A").p < 1e-4);
  // Coefficients are half the effects; the constant is the grand mean 70.0625.
  CHECK(f.beta(0) == Approx(70.0625));
  CHECK(f.beta(1) == Approx(10.8125));
}

TEST_CASE("2^2 with five centre points: effects, curvature, pure error", "[analysis][anova]") {
  // Montgomery Example 6.7 (chemical process yield): factorial runs (1) = 39.3, a = 40.9,
  // b = 40.0, ab = 41.5; centre runs 40.3, 40.5, 40.7, 40.2, 40.6.
  Design d = full_factorial(2);
  add_center_points(d, 5);
  Eigen::VectorXd y(9);
  y << 39.3, 40.9, 40.0, 41.5, 40.3, 40.5, 40.7, 40.2, 40.6;
  const AnalysisResult a = analyze(d, y, "yield", {});
  const auto e = effects_of(a);
  CHECK(e.at("A") == Approx(1.55));
  CHECK(e.at("B") == Approx(0.65));
  CHECK(e.at("AB") == Approx(-0.05));
  // SS_A = 2.4025, SS_B = 0.4225, SS_AB = 0.0025; SS_curvature = nF nC (ybarF - ybarC)^2 /
  // (nF + nC) = 20 (40.425 - 40.46)^2 / 9 = 0.0027; pure error 0.1720 on 4 df.
  CHECK(row(a.table, "A").ss == Approx(2.4025));
  CHECK(row(a.table, "B").ss == Approx(0.4225));
  CHECK(row(a.table, "AB").ss == Approx(0.0025));
  CHECK(row(a.table, "Curvature").ss == Approx(20 * 0.035 * 0.035 / 9));
  CHECK(row(a.table, "Residual error").ss == Approx(0.1720));
  CHECK(row(a.table, "Residual error").df == 4);
  CHECK(row(a.table, "A").f == Approx(2.4025 / 0.043));
  CHECK(row(a.table, "Curvature").f == Approx(0.0027 / 0.043).margin(0.002));
  CHECK(a.table.df_pure_error == 4);
  CHECK(a.table.ss_pure_error == Approx(0.1720));
}

TEST_CASE("aliased terms are named, not estimated", "[analysis]") {
  // 2^(4-1) with D = ABC: AB = CD, AC = BD, AD = BC.
  const Design d = fractional_factorial(4, parse_generators("D=ABC", 4));
  Eigen::VectorXd y(8);
  y << 1, 4, 2, 8, 3, 5, 7, 6;
  const AnalysisResult a = analyze(d, y, "y", {});
  CHECK(a.fit.columns.size() == 8);
  std::map<std::string, std::string> alias;
  for (const auto& al : a.fit.aliased)
    if (al.aliases.size() == 1 && std::fabs(al.aliases[0].second - 1.0) < 1e-12) alias[al.term] = al.aliases[0].first;
  CHECK(alias["CD"] == "AB");
  CHECK(alias["BD"] == "AC");
  CHECK(alias["BC"] == "AD");
  CHECK(alias["BCD"] == "A");
  CHECK(alias["ABCD"] == "1");
  // Least squares on an orthogonal design is the closed form beta_j = x_j'y / N.
  for (std::size_t j = 1; j < a.fit.columns.size(); ++j) {
    const Eigen::VectorXd c = term_column(a.fit.columns[j].term, d.coded);
    CHECK(a.fit.beta(static_cast<Eigen::Index>(j)) == Approx(c.dot(y) / 8.0).margin(1e-12));
  }
}

TEST_CASE("Plackett-Burman data get the main-effects model", "[analysis]") {
  // y = 10 + 3 A - 2 C + 0.5 K exactly: main effects 6, -4, 1 and nothing else.
  const Design d = plackett_burman(11, 12);
  Eigen::VectorXd y = 10 + 3 * d.coded.col(0).array() - 2 * d.coded.col(2).array() + 0.5 * d.coded.col(9).array();  // K is the 10th letter (I is skipped)
  const AnalysisResult a = analyze(d, y, "y", {});
  CHECK(a.model == ModelKind::linear);
  const auto e = effects_of(a);
  CHECK(e.size() == 11);
  CHECK(e.at("A") == Approx(6.0));
  CHECK(e.at("C") == Approx(-4.0));
  CHECK(e.at("K") == Approx(1.0));
  CHECK(e.at("B") == Approx(0.0).margin(1e-12));
}

TEST_CASE("second-order surface: Montgomery's CCD example", "[analysis][rsm]") {
  // Montgomery, Example 11.2 (chemical process, CCD with alpha = 1.414 and 5 centre points).
  Eigen::MatrixXd x(13, 2);
  x << -1, -1, 1, -1, -1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1.414, 0, -1.414, 0, 0, 1.414, 0, -1.414;
  Eigen::VectorXd y(13);
  y << 76.5, 78.0, 77.0, 79.5, 79.9, 80.3, 80.0, 79.7, 79.8, 78.4, 75.6, 78.5, 77.0;
  Design d = make_design("ccd", x, PointType::factorial);
  for (int i = 4; i < 9; ++i) d.point_type[static_cast<std::size_t>(i)] = PointType::center;
  const AnalysisResult a = analyze(d, y, "yield", {});
  REQUIRE(a.model == ModelKind::quadratic);
  std::map<std::string, double> b;
  for (std::size_t j = 0; j < a.fit.columns.size(); ++j) b[a.fit.columns[j].label] = a.fit.beta(static_cast<Eigen::Index>(j));
  // Published fit: y = 79.94 + 0.995 x1 + 0.515 x2 - 1.376 x1^2 - 1.001 x2^2 + 0.250 x1 x2.
  CHECK(b["1"] == Approx(79.94).margin(0.005));
  CHECK(b["A"] == Approx(0.995).margin(0.0005));
  CHECK(b["B"] == Approx(0.515).margin(0.0005));
  CHECK(b["A^2"] == Approx(-1.376).margin(0.0005));
  CHECK(b["B^2"] == Approx(-1.001).margin(0.0005));
  CHECK(b["AB"] == Approx(0.250).margin(1e-9));
  // Stationary point x1 = 0.389, x2 = 0.306, y = 80.21; eigenvalues -0.9634 and -1.4141.
  REQUIRE(a.canonical);
  CHECK(a.canonical->stationary(0) == Approx(0.389).margin(0.001));
  CHECK(a.canonical->stationary(1) == Approx(0.306).margin(0.001));
  CHECK(a.canonical->predicted == Approx(80.21).margin(0.005));
  CHECK(a.canonical->eigenvalues(0) == Approx(-1.4141).margin(0.0005));
  CHECK(a.canonical->eigenvalues(1) == Approx(-0.9634).margin(0.0005));
  CHECK(a.canonical->nature == "maximum");
  // Pure error from the centre replicates, by hand: mean 79.94, SS = 0.2120 on 4 df; lack of
  // fit takes the remaining 3 residual df.
  CHECK(a.table.ss_pure_error == Approx(0.2120));
  CHECK(row(a.table, "Lack of fit").df == 3);
  CHECK(row(a.table, "Lack of fit").ss + row(a.table, "Pure error").ss == Approx(row(a.table, "Residual error").ss));
}

TEST_CASE("second-order surface recovers a known quadratic exactly", "[analysis][rsm]") {
  // y = 80 + 2 x1 - 3 x2 - x1^2 - 2 x2^2 + x1 x2: gradient zero at x1 = 5/7, x2 = -4/7.
  CcdOptions o;
  o.center = 3;
  const Design d = central_composite(2, o);
  Eigen::VectorXd y(d.runs());
  for (int i = 0; i < d.runs(); ++i) {
    const double x1 = d.coded(i, 0), x2 = d.coded(i, 1);
    y(i) = 80 + 2 * x1 - 3 * x2 - x1 * x1 - 2 * x2 * x2 + x1 * x2;
  }
  const AnalysisResult a = analyze(d, y, "y", {});
  REQUIRE(a.canonical);
  CHECK(a.fit.r2 == Approx(1.0).margin(1e-12));
  CHECK(a.canonical->stationary(0) == Approx(5.0 / 7.0).margin(1e-10));
  CHECK(a.canonical->stationary(1) == Approx(-4.0 / 7.0).margin(1e-10));
  const double xs = 5.0 / 7.0, ys = -4.0 / 7.0;
  CHECK(a.canonical->predicted == Approx(80 + 2 * xs - 3 * ys - xs * xs - 2 * ys * ys + xs * ys).margin(1e-10));
  // B = [[-1, 0.5], [0.5, -2]]: eigenvalues (-3 -+ sqrt 2) / 2.
  CHECK(a.canonical->eigenvalues(0) == Approx((-3 - std::sqrt(2.0)) / 2).margin(1e-10));
  CHECK(a.canonical->eigenvalues(1) == Approx((-3 + std::sqrt(2.0)) / 2).margin(1e-10));
}

TEST_CASE("predicted R^2 from PRESS matches leave-one-out refits", "[analysis][rsm]") {
  CcdOptions o;
  o.center = 4;
  const Design d = central_composite(2, o);
  Eigen::VectorXd y(d.runs());
  for (int i = 0; i < d.runs(); ++i) y(i) = 3 + d.coded(i, 0) - d.coded(i, 1) * d.coded(i, 1) + 0.1 * std::sin(7.0 * i);
  const AnalysisResult a = analyze(d, y, "y", {});
  double press = 0;
  for (int i = 0; i < d.runs(); ++i) {
    FitRequest r;
    r.coded.resize(d.runs() - 1, 2);
    r.y.resize(d.runs() - 1);
    for (int m = 0, row = 0; m < d.runs(); ++m)
      if (m != i) { r.coded.row(row) = d.coded.row(m); r.y(row++) = y(m); }
    for (const auto& c : a.fit.columns)
      if (c.kind == ColumnKind::term) r.terms.push_back(c.term);
    const LinearFit f = fit_linear_model(r);
    press += std::pow(y(i) - f.predict(d.coded.row(i).transpose()), 2);
  }
  CHECK(a.fit.press == Approx(press).epsilon(1e-9));
  CHECK(a.fit.r2_pred == Approx(1 - press / a.fit.sst).epsilon(1e-9));
}

TEST_CASE("Derringer-Suich desirability", "[desirability]") {
  DesirabilitySpec mx{"y1", Goal::maximize, 50, 80, 0, 1, 1, 1};
  CHECK(desirability(mx, 40) == 0.0);
  CHECK(desirability(mx, 65) == Approx(0.5));
  CHECK(desirability(mx, 90) == 1.0);
  mx.s = 2;
  CHECK(desirability(mx, 65) == Approx(0.25));
  DesirabilitySpec mn{"y2", Goal::minimize, 0, 10, 20, 1, 1, 1};
  CHECK(desirability(mn, 15) == Approx(0.5));
  CHECK(desirability(mn, 5) == 1.0);
  DesirabilitySpec tg{"y3", Goal::target, 60, 65, 75, 1, 0.5, 1};
  CHECK(desirability(tg, 62.5) == Approx(0.5));
  CHECK(desirability(tg, 70) == Approx(std::sqrt(0.5)));
  CHECK(desirability(tg, 76) == 0.0);
  // D = (d1 d2)^(1/2) with equal importance; weighted geometric mean otherwise.
  std::vector<DesirabilitySpec> s{{"a", Goal::maximize, 0, 1, 0, 1, 1, 1}, {"b", Goal::maximize, 0, 1, 0, 1, 1, 3}};
  CHECK(overall_desirability(s, {0.25, 1.0}) == Approx(std::pow(0.25, 0.25)));
  // Optimiser: maximise y = -(x1 - 0.3)^2 - (x2 + 0.2)^2 with target-type goal at 0.
  std::vector<DesirabilitySpec> one{{"y", Goal::maximize, -2, 0, 0, 1, 1, 1}};
  std::vector<std::function<double(const Eigen::VectorXd&)>> models{
      [](const Eigen::VectorXd& x) { return -std::pow(x(0) - 0.3, 2) - std::pow(x(1) + 0.2, 2); }};
  const auto opt = maximize_desirability(one, models, 2, 1.0, 1);
  CHECK(opt.x(0) == Approx(0.3).margin(1e-5));
  CHECK(opt.x(1) == Approx(-0.2).margin(1e-5));
  CHECK(opt.D == Approx(1.0).margin(1e-9));
}

TEST_CASE("blocked 2^4: block effect separated, confounded ABCD reported", "[analysis][blocking]") {
  // Montgomery Example 7.2: the filtration experiment in two blocks with ABCD confounded;
  // the block containing (1) ran 20 units low. SS_blocks = 1387.5625, every other effect as in
  // Example 6.2.
  Design d = full_factorial(4);
  block_two_level(d, 2);
  Eigen::VectorXd y = filtration();
  for (int i = 0; i < 16; ++i)
    if (d.coded.row(i).prod() > 0) y(i) -= 20;
  const AnalysisResult a = analyze(d, y, "rate", {});
  CHECK(row(a.table, "Blocks").ss == Approx(1387.5625));
  CHECK(row(a.table, "Blocks").df == 1);
  const auto e = effects_of(a);
  CHECK(e.count("ABCD") == 0);
  CHECK(e.at("A") == Approx(21.625));
  CHECK(e.at("AC") == Approx(-18.125));
  CHECK(e.at("BCD") == Approx(-2.625));
  bool reported = false;
  for (const auto& al : a.fit.aliased)
    if (al.term == "ABCD") reported = !al.aliases.empty() && al.aliases.back().first.rfind("block", 0) == 0;
  CHECK(reported);
}

TEST_CASE("general full factorial with mixed levels", "[design]") {
  const Design d = general_full_factorial({3, 2, 4});
  CHECK(d.runs() == 24);
  CHECK(d.kind == "general");
  // Levels equally spaced on [-1, 1], each appearing equally often.
  for (int j = 0; j < 3; ++j) {
    std::map<double, int> c;
    for (int i = 0; i < 24; ++i) ++c[d.coded(i, j)];
    const int levels[] = {3, 2, 4};
    CHECK(static_cast<int>(c.size()) == levels[j]);
    for (const auto& [v, n] : c) CHECK(n == 24 / levels[j]);
  }
  CHECK(d.coded(1, 0) == Approx(0.0));
  CHECK(d.coded(3, 1) == 1.0);
  // A 3-level factor gets a quadratic term in the automatic model.
  Eigen::VectorXd y(24);
  for (int i = 0; i < 24; ++i) y(i) = 1 + 2 * d.coded(i, 0) * d.coded(i, 0) + d.coded(i, 2) + 0.5 * d.coded(i, 1);
  const AnalysisResult a = analyze(d, y, "y", {});
  std::map<std::string, double> b;
  for (std::size_t j = 0; j < a.fit.columns.size(); ++j) b[a.fit.columns[j].label] = a.fit.beta(static_cast<Eigen::Index>(j));
  CHECK(b.at("A^2") == Approx(2.0));
  CHECK(b.at("C") == Approx(1.0));
  CHECK(b.count("B^2") == 0);
}
