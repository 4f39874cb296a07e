// The campaign reader and figures against the fixture tests/reports/data/campaign (the output of
// a real `bpmcal calibrate` twin run, best/ cut to six records) and hand-made views.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "calibration/util/input_error.hpp"
#include "reports/campaign_adapter.hpp"
#include "reports/campaign_section.hpp"
#include "tests/reports/chromium.hpp"
#include "tests/reports/xml_check.hpp"

namespace fs = std::filesystem;
using namespace bpmcal::reports;
namespace test = bpmcal::reports::test;

namespace {

const fs::path kFixture = fs::path(BPMCAL_SOURCE_DIR) / "tests/reports/data/campaign";

std::string error_of(const fs::path& folder) {
  try {
    read_campaign(folder);
  } catch (const bpmcal::InputError& e) {
    return e.what();
  }
  return "no error";
}

// A copy of the fixture's calibration.json and history.csv with `from` replaced by `to` in the JSON.
fs::path mutated(const fs::path& dir, const std::string& from, const std::string& to) {
  fs::create_directories(dir);
  std::string text = test::read_all(kFixture / "calibration.json");
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  std::ofstream(dir / "calibration.json") << text;
  fs::copy_file(kFixture / "history.csv", dir / "history.csv", fs::copy_options::overwrite_existing);
  return dir;
}

// The report's HTML, checked to be well-formed XML first (the failure names the error).
std::string well_formed_html(const HtmlReport& r) {
  const std::string html = r.html();
  const auto check = test::check_xml(html, true);
  INFO(check.error.value_or(""));
  REQUIRE_FALSE(check.error);
  return html;
}

double attr(const std::string& element, const std::string& name) {
  const std::regex re(" " + name + "=\"([-0-9.e]+)\"");
  std::smatch m;
  if (!std::regex_search(element, m, re)) return std::nan("");
  return std::stod(m[1]);
}

}  // namespace

TEST_CASE("campaign reader: the fixture's values are read as written") {
  const CampaignView c = read_campaign(kFixture);
  CHECK(c.name == "tiny");
  CHECK(c.provenance.dataset == "lab");
  CHECK(c.provenance.dataset_sha256 == "dc6fd3a56db4bc2adf8c7ca2f2277e08ac3ee87771378efe4f9182d0ba1ad0d4");
  CHECK(c.provenance.bpmcal_version == "0.1.0");
  CHECK(c.provenance.evaluations == 27);
  CHECK(c.provenance.virtual_tests_simulated == 324);
  CHECK(c.provenance.tests_per_evaluation == 12);
  REQUIRE(c.parameters.size() == 2);
  CHECK(c.parameters[0].name == "kn");
  CHECK(c.parameters[0].units == "N/m3");
  CHECK(c.parameters[0].value == 6931770233228.77);
  CHECK(c.parameters[0].standard_error == 1244835874070.87);
  CHECK(c.parameters[1].standard_error == 11593738.363547);
  CHECK(c.parameters[1].identifiable);
  CHECK(c.parameters[0].screening.rfind("active: the 5-run design", 0) == 0);
  REQUIRE(c.fixed.size() == 1);
  CHECK(c.fixed[0].value == 1e10);
  REQUIRE(c.correlation.size() == 2);
  CHECK(c.correlation[0][1] == -0.720958514775955);
  REQUIRE(c.targets.size() == 2);
  CHECK(c.targets[0].measured == 36490778.3801341);
  // The recorded residual is the relative error of achieved against measured.
  for (const auto& t : c.targets) CHECK(t.residual == Approx((t.achieved - t.measured) / t.measured).epsilon(1e-12));
  // ... and the objective their weighted sum of squares.
  double obj = 0;
  for (const auto& t : c.targets) obj += t.weight * t.residual * t.residual;
  CHECK(c.objective == Approx(obj).epsilon(1e-9));
  // The calibrated value is the coded level mapped through the range on its scale.
  for (const auto& p : c.parameters) {
    CHECK(natural_of(p, p.coded) == Approx(p.value).epsilon(1e-9));
    CHECK(coded_of(p, p.value) == Approx(p.coded).margin(1e-9));
  }
  REQUIRE(c.screening.responses.size() == 3);
  CHECK(c.screening.responses[2].response == "objective");
  CHECK(c.screening.responses[2].main_effects[1] == std::pair<std::string, double>{"sigma_c", 2.05617820471497});
  REQUIRE(c.fitting.surrogates.size() == 2);
  REQUIRE(c.fitting.surrogates[0].terms.size() == 6);
  CHECK(c.fitting.surrogates[0].terms[3].label == "AB");
  CHECK(c.fitting.surrogates[0].terms[3].powers == std::vector<int>{1, 1});
  CHECK(c.fitting.surrogates[0].terms[5].powers == std::vector<int>{0, 2});
  // history.csv joined on the evaluation number: one entry per row of the file.
  std::ifstream csv(kFixture / "history.csv");
  std::size_t rows = 0;
  for (std::string line; std::getline(csv, line);) rows += line.empty() ? 0 : 1;
  REQUIRE(c.history.size() == rows - 1);
  REQUIRE(c.history_has_parameters());
  CHECK(c.history[0].parameters == std::vector<double>{2e12, 2e7});
  CHECK(c.history[2].objective == 18.0);
  CHECK(c.history.back().stage == "refinement");
}

TEST_CASE("campaign surrogates: polynomial in the coded letters and the objective from the targets") {
  const CampaignView c = read_campaign(kFixture);
  const double A = 0.5, B = -0.3;
  // mean_strength: 1, A, B, AB, A^2, B^2 with the fixture's coefficients, written out by hand.
  const double ln_ms = 17.4812456798745 + 0.00479707117152728 * A + 0.838213853298591 * B + 0.224175500267791 * A * B +
                       0.0147608562311774 * A * A - 0.40465763297405 * B * B;
  CHECK(c.fitting.surrogates[0].predict({A, B}) == Approx(ln_ms).epsilon(1e-14));
  // A hand-made campaign: one target measured 2, surrogate ln y = ln 3 + A: r = (3 e^A - 2) / 2.
  CampaignView h;
  h.targets = {{bpmcal::calib::TargetKind::mean_strength, "mean_strength", "Pa", 4.0, 2.0, 0, 0, 0}};
  h.fitting.active = {"a"};
  h.fitting.surrogates = {{"mean_strength", 1, 1, 5, "quadratic", {{"1", {0}, std::log(3.0)}, {"A", {1}, 1.0}}}};
  const double r = (3 * std::exp(0.2) - 2) / 2;
  CHECK(surrogate_objective(h, {0.2}) == Approx(4 * r * r).epsilon(1e-12));
  // strength_distance is predicted directly, never below 0.
  h.targets = {{bpmcal::calib::TargetKind::strength_distance, "strength_distance", "-", 1.0, 0.0, 0, 0, 0}};
  h.fitting.surrogates = {{"strength_distance", 1, 1, 5, "quadratic", {{"1", {0}, -0.5}, {"A", {1}, 1.0}}}};
  CHECK(surrogate_objective(h, {0.8}) == Approx(0.09).epsilon(1e-12));
  CHECK(surrogate_objective(h, {0.1}) == 0.0);
  h.fitting.surrogates.clear();
  CHECK(std::isnan(surrogate_objective(h, {0.1})));
}

TEST_CASE("campaign reader: errors name file and line and key") {
  test::TempDir dir("campaign-errors");
  CHECK(error_of(dir.path / "nope").find("not a folder") != std::string::npos);
  CHECK(error_of(dir.path).find("calibration.json: --campaign: missing") != std::string::npos);
  {
    const fs::path d = mutated(dir.path / "type", "\"value\": 63083562.9166167", "\"value\": \"big\"");
    const std::string e = error_of(d);
    // calibration.json is machine-written: the key's path names the place (JSON values carry no lines).
    CHECK(e == (d / "calibration.json").string() + ": parameters[1].value: expected a number, found a string");
  }
  CHECK(error_of(mutated(dir.path / "missing", "\"best_evaluation\"", "\"best_eval\"")).find(": best_evaluation: missing") !=
        std::string::npos);
  CHECK(error_of(mutated(dir.path / "syntax", "\"mass_scale\": 17.950098725543,", "\"mass_scale\": 17.95,,"))
            .find("not valid JSON: [json.exception.parse_error.101] parse error at line") != std::string::npos);
  CHECK(error_of(mutated(dir.path / "term", "\"term\": \"AB\"", "\"term\": \"AC\"")).find("names no active parameter") !=
        std::string::npos);
  CHECK(error_of(mutated(dir.path / "format", "bpmcal calibration 1", "something else")).find("format: expected") !=
        std::string::npos);
  // history.csv from another run (fewer rows) is refused, not silently joined.
  {
    const fs::path d = mutated(dir.path / "history", "\"name\": \"tiny\"", "\"name\": \"tiny\"");
    std::string h = test::read_all(d / "history.csv");
    h.erase(h.rfind('\n', h.size() - 2) + 1);
    std::ofstream(d / "history.csv") << h;
    CHECK(error_of(d).find("26 of the 27 evaluations") != std::string::npos);
  }
}

TEST_CASE("campaign convergence plot: one marker per evaluation where its numbers say") {
  const CampaignView c = read_campaign(kFixture);
  const Figure f = convergence_figure(c);
  const std::string svg = f.svg("t");
  REQUIRE_FALSE(test::check_xml(svg, false).error);
  const PlotFrame fr = f.frame();
  // Scatter groups in order: one per stage (in order of first appearance), then the best star.
  std::vector<std::string> stages;
  for (const auto& h : c.history) {
    if (std::find(stages.begin(), stages.end(), h.stage) == stages.end()) stages.push_back(h.stage);
  }
  REQUIRE(stages.size() == 4);
  std::vector<std::vector<std::string>> groups;
  for (auto at = svg.find("<g class=\"scatter\">"); at != std::string::npos; at = svg.find("<g class=\"scatter\">", at + 1)) {
    const auto end = svg.find("</g>", at);
    const std::string body = svg.substr(at, end - at);
    std::vector<std::string> marks;
    const std::regex el("<(circle|rect|path)[^>]*>");
    for (auto it = std::sregex_iterator(body.begin(), body.end(), el); it != std::sregex_iterator(); ++it) marks.push_back(it->str());
    groups.push_back(marks);
  }
  REQUIRE(groups.size() == stages.size() + 1);
  std::size_t total = 0;
  for (std::size_t k = 0; k < stages.size(); ++k) {
    std::vector<const HistoryEntry*> rows;
    for (const auto& h : c.history) {
      if (h.stage == stages[k]) rows.push_back(&h);
    }
    REQUIRE(groups[k].size() == rows.size());
    total += rows.size();
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const std::string& m = groups[k][i];
      const double px = fr.x(rows[i]->evaluation), py = fr.y(rows[i]->objective);
      if (m.rfind("<circle", 0) == 0) {
        CHECK(attr(m, "cx") == Approx(px).margin(0.01));
        CHECK(attr(m, "cy") == Approx(py).margin(0.01));
      } else if (m.rfind("<rect", 0) == 0) {
        CHECK(attr(m, "x") + attr(m, "width") / 2 == Approx(px).margin(0.02));
        CHECK(attr(m, "y") + attr(m, "height") / 2 == Approx(py).margin(0.02));
      } else {
        // Triangles and diamonds start at their top vertex, straight above the point.
        std::smatch mm;
        REQUIRE(std::regex_search(m, mm, std::regex("d=\"M([-0-9.]+),")));
        CHECK(std::stod(mm[1]) == Approx(px).margin(0.01));
      }
    }
  }
  CHECK(total == c.history.size());
  REQUIRE(groups.back().size() == 1);  // the best point
  // The y axis is logarithmic: a decade is the same height wherever it is.
  CHECK(fr.y(1e-3) - fr.y(1e-2) == Approx(fr.y(1e-1) - fr.y(1.0)).margin(1e-6));
}

TEST_CASE("campaign screening charts: bars are |effect| over Lenth's margin with a line at 1") {
  const CampaignView c = read_campaign(kFixture);
  const std::vector<BarChart> charts = screening_charts(c);
  REQUIRE(charts.size() == c.screening.responses.size());
  for (std::size_t k = 0; k < charts.size(); ++k) {
    const std::string svg = charts[k].svg("b");
    REQUIRE_FALSE(test::check_xml(svg, false).error);
    const auto& s = c.screening.responses[k];
    // Largest ratio first: the first bar's width.
    double top = 0;
    for (const auto& [n, e] : s.main_effects) top = std::max(top, std::abs(e) / s.lenth_margin);
    const double want = charts[k].value_px(top) - charts[k].value_px(0);
    bool found = false;
    const std::regex el("<rect[^>]*>");
    for (auto it = std::sregex_iterator(svg.begin(), svg.end(), el); it != std::sregex_iterator(); ++it) {
      if (std::abs(attr(it->str(), "width") - want) < 0.02) found = true;
    }
    CHECK(found);
    CHECK(svg.find("Lenth&#39;s ME = ") != std::string::npos);
  }
}

TEST_CASE("campaign surfaces: surrogates that do not predict are left out with their predicted R²") {
  const CampaignView c = read_campaign(kFixture);  // R²_pred -3.06 and -124 (8 points each)
  const SurfaceFigure obj = objective_surface(c);
  CHECK_FALSE(obj.figure);
  CHECK(obj.caption.find("figure left out") != std::string::npos);
  const std::vector<SurfaceFigure> tf = target_surfaces(c);
  REQUIRE(tf.size() == 2);
  CHECK_FALSE(tf[0].figure);
  CHECK(tf[0].caption == "Surrogate of mean_strength: the surrogate does not predict: R²_pred -3.06 (8 points), below 0.5 — figure left out.");
  // A constant surrogate (the main job's, when no fit predicts) is never drawn, whatever its R².
  CampaignView k = c;
  for (auto& s : k.fitting.surrogates) {
    s.terms.resize(1);
    s.r2_pred = 0.9;
  }
  CHECK_FALSE(target_surfaces(k)[0].figure);
  CHECK(target_surfaces(k)[0].caption.find("a constant") != std::string::npos);
}

TEST_CASE("campaign surfaces: the measured line lies where the surrogate equals the target") {
  CampaignView c = read_campaign(kFixture);
  // The fixture's polynomials with a predicted R² that passes, so that the surfaces are drawn.
  for (auto& s : c.fitting.surrogates) s.r2_pred = 0.9;
  const SurfaceFigure obj = objective_surface(c);
  REQUIRE(obj.figure);
  REQUIRE_FALSE(test::check_xml(obj.figure->svg("o"), false).error);
  const std::vector<SurfaceFigure> tfs = target_surfaces(c);
  REQUIRE(tfs.size() == c.fitting.surrogates.size());
  std::vector<Figure> tf;
  for (const auto& s : tfs) {
    REQUIRE(s.figure);
    tf.push_back(*s.figure);
  }
  CHECK(tfs[0].caption.find("the red line is where the prediction equals the measured value, 36.49 MPa") != std::string::npos);
  // Axes in natural units: the log-scaled kn axis spans its range.
  const PlotFrame fr = tf[0].frame();
  CHECK(fr.x(c.parameters[0].low) == Approx(fr.left).margin(0.01));
  CHECK(fr.x(c.parameters[0].high) == Approx(fr.left + fr.width).margin(0.01));
  CHECK(fr.y(c.parameters[1].high) == Approx(fr.top).margin(0.01));
  // The red measured-value line of mean_strength: map its pixels back to (kn, sigma_c), code
  // them, and the surrogate there must give the measured strength.
  const std::string svg = tf[0].svg("m");
  const auto from = svg.find("<g class=\"data\""), to = svg.find("<g class=\"scatter\">");
  REQUIRE(from != std::string::npos);
  const std::string data = svg.substr(from, to - from);
  auto inverse = [](const AxisMap& m, double px) {
    const double t0 = scale_transform(m.kind, m.lo), t1 = scale_transform(m.kind, m.hi);
    return scale_inverse(m.kind, t0 + (px - m.pixel_lo) / (m.pixel_hi - m.pixel_lo) * (t1 - t0));
  };
  const double measured_MPa = c.targets[0].measured * 1e-6;
  int points = 0;
  // One <path ...> element at a time, read by hand: std::regex recurses once per character and
  // a long contour path overflows the stack under AddressSanitizer.
  for (std::size_t at = data.find("<path"); at != std::string::npos; at = data.find("<path", at + 1)) {
    const std::string element = data.substr(at, data.find('>', at) + 1 - at);
    const std::size_t d = element.find(" d=\"M");
    if (element.find("stroke=\"#ff3b30\"") == std::string::npos || d == std::string::npos) continue;
    // d="Mx0,y0Lx1,y1" exactly: a two-point segment of the measured line.
    const char* from = element.c_str() + d + 5;
    char* end = nullptr;
    double v[4];
    bool ok = true;
    for (int q = 0; q < 4 && ok; ++q) {
      v[q] = std::strtod(from, &end);
      ok = end != from && *end == (q == 0 || q == 2 ? ',' : q == 1 ? 'L' : '"');
      from = end + 1;
    }
    if (!ok) continue;
    for (int k : {0, 2}) {
      const double kn = inverse(fr.x, v[k]), sc = inverse(fr.y, v[k + 1]);
      const std::vector<double> u = {coded_of(c.parameters[0], kn), coded_of(c.parameters[1], sc)};
      CHECK(std::exp(c.fitting.surrogates[0].predict(u)) * 1e-6 == Approx(measured_MPa).epsilon(0.005));
      ++points;
    }
  }
  CHECK(points >= 10);
  CHECK(target_display_unit("mean_strength", "Pa").factor == 1e-6);
  CHECK(target_display_unit("median_compression", "-").unit == "%");
}

TEST_CASE("campaign sections: a bare campaign (one parameter and no screening or surrogates) still reports") {
  CampaignView c;
  c.name = "bare";
  c.provenance.bpmcal_version = "0.1.0";
  c.provenance.evaluations = 3;
  CampaignParameter sigma;
  sigma.name = "sigma_c";
  sigma.units = "Pa";
  sigma.value = 5e7;
  sigma.low = 1e7;
  sigma.high = 1e8;
  sigma.scale = "log";
  sigma.active = true;
  sigma.screening = "active: the only free parameter";
  c.parameters = {sigma};
  c.targets = {{bpmcal::calib::TargetKind::strength_distance, "strength_distance", "-", 1.0, 0.0, 0.05, 0.05, std::nan("")}};
  c.objective = 0.0025;
  c.best_evaluation = 3;
  c.history = {{1, "fitting design", 0.01, {}}, {2, "fitting design", std::nan(""), {}}, {3, "direct search", 0.0025, {}}};
  HtmlReport r("t");
  add_campaign_overview(r, c, "");
  add_campaign_search(r, c);
  const std::string html = well_formed_html(r);
  CHECK(r.figure_count() == 1);  // convergence only: no screening, no surfaces with one parameter
  // No standard error: a dash, and the row flagged as not identifiable.
  CHECK(html.find("<tr class=\"warning\"><td>sigma_c</td><td class=\"num\">5e+07</td><td class=\"num\">\xE2\x80\x93</td>") !=
        std::string::npos);
  // strength_distance is measured as 0: no relative error.
  CHECK(html.find("<td>strength_distance</td><td>–</td><td class=\"num\">0</td><td class=\"num\">0.05</td><td class=\"num\">–</td>") !=
        std::string::npos);
  // The failed evaluation (no objective) has no marker: 2 evaluations + the best star.
  const std::string svg = convergence_figure(c).svg("c");
  std::size_t marks = 0;
  for (auto at = svg.find("<g class=\"scatter\">"); at != std::string::npos; at = svg.find("<g class=\"scatter\">", at + 1)) {
    const std::string g = svg.substr(at, svg.find("</g>", at) - at);
    for (const char* el : {"<circle", "<rect", "<path"}) {
      for (auto k = g.find(el); k != std::string::npos; k = g.find(el, k + 1)) ++marks;
    }
  }
  CHECK(marks == 3);
  CHECK_FALSE(objective_surface(c).figure);
  CHECK(target_surfaces(c).empty());
}

TEST_CASE("campaign reader: stage 4's candidates are read and tabled, the chosen one marked") {
  test::TempDir dir("campaign_validation");
  const fs::path d = mutated(dir.path / "c", "\"history\": [",
                             "\"validation\": {\"ran\": true, \"tests_per_candidate\": 32, \"candidates\": ["
                             "{\"evaluation\": 35, \"stage\": \"direct search\", \"plan_objective\": 0.00194, "
                             "\"validation_objective\": 0.00739, \"pooled_objective\": 0.00341, \"chosen\": false}, "
                             "{\"evaluation\": 32, \"stage\": \"direct search\", \"plan_objective\": 0.00285, "
                             "\"validation_objective\": 0.00097, \"pooled_objective\": 0.001, \"chosen\": true}]}, "
                             "\"tests_behind_targets\": 64, \"history\": [");
  const CampaignView c = read_campaign(d);
  REQUIRE(c.validation.ran);
  CHECK(c.validation.tests_per_candidate == 32);
  CHECK(c.tests_behind_targets == 64);
  REQUIRE(c.validation.candidates.size() == 2);
  CHECK(c.validation.candidates[0].evaluation == 35);
  CHECK(c.validation.candidates[0].validation_objective == 0.00739);
  CHECK_FALSE(c.validation.candidates[0].chosen);
  CHECK(c.validation.candidates[1].chosen);
  CHECK(c.validation.candidates[1].pooled_objective == 0.001);
  HtmlReport r("t");
  add_campaign_search(r, c);
  const std::string html = well_formed_html(r);
  CHECK(html.find("run again on 32 other rocks") != std::string::npos);
  CHECK(html.find("those of the pooled rocks (64)") != std::string::npos);
  CHECK(html.find("<tr class=\"best\"><td class=\"num\">32</td><td>direct search</td><td class=\"num\">0.00285</td>") !=
        std::string::npos);
  // The fixture without stage 4 reads as before.
  CHECK_FALSE(read_campaign(kFixture).validation.ran);
}

TEST_CASE("campaign reader: several models are read, each candidate's model column and the models table") {
  test::TempDir dir("campaign_models");
  const fs::path d = mutated(dir.path / "c", "\"history\": [",
                             "\"validation\": {\"ran\": true, \"tests_per_candidate\": 32, \"candidates\": ["
                             "{\"evaluation\": 35, \"stage\": \"fitting\", \"plan_objective\": 0.00194, "
                             "\"validation_objective\": 0.00739, \"pooled_objective\": 0.00341, \"chosen\": false, \"model\": 0}, "
                             "{\"evaluation\": 70, \"stage\": \"direct search\", \"plan_objective\": 0.00285, "
                             "\"validation_objective\": 0.00097, \"pooled_objective\": 0.0003, \"chosen\": true, \"model\": 1}], "
                             "\"models\": [{\"active\": [\"kn\", \"sigma_c\"], \"bootstrap_fraction\": 0.335, "
                             "\"best_pooled_objective\": 0.00341, \"chosen\": false}, {\"active\": [\"sigma_c\"], "
                             "\"bootstrap_fraction\": 0.305, \"best_pooled_objective\": 0.0003, \"chosen\": true}]}, "
                             "\"tests_behind_targets\": 64, \"history\": [");
  const CampaignView c = read_campaign(d);
  REQUIRE(c.validation.models.size() == 2);
  CHECK(c.validation.models[0].active == std::vector<std::string>{"kn", "sigma_c"});
  CHECK(c.validation.models[1].bootstrap_fraction == 0.305);
  CHECK(c.validation.models[1].chosen);
  CHECK(c.validation.candidates[1].model == 1);
  HtmlReport r("t");
  add_campaign_search(r, c);
  const std::string html = well_formed_html(r);
  // The candidate row carries its model (1-based), and the models table marks the chosen one.
  CHECK(html.find("<tr class=\"best\"><td class=\"num\">70</td><td>direct search</td><td class=\"num\">2</td>") !=
        std::string::npos);
  CHECK(html.find("<tr class=\"best\"><td class=\"num\">2</td><td>sigma_c</td><td class=\"num\">30.5</td>") !=
        std::string::npos);
}

TEST_CASE("campaign reader: the Jacobian behind the standard errors and the rocks each value needs") {
  test::TempDir dir("campaign_jacobian");
  const fs::path d = mutated(dir.path / "c", "\"covariance\": true\n",
                             "\"covariance\": true, \"jacobian\": {\"method\": \"regression\", \"points\": 23, "
                             "\"radius_coded\": 0.3, \"scatter_standard_errors\": 0.64, "
                             "\"central_difference_standard_errors\": {\"kn\": 1e12, \"sigma_c\": 9e6}}\n");
  {
    std::string text = test::read_all(d / "calibration.json");
    const std::string from = "\"standard_error\": 11593738.363547,\n      \"identifiable\": true";
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), from + ", \"rocks_factor_for_10_percent\": 12.8");
    std::ofstream(d / "calibration.json") << text;
  }
  const CampaignView c = read_campaign(d);
  CHECK(c.refinement.jacobian_method == "regression");
  CHECK(c.refinement.jacobian_points == 23);
  CHECK(c.refinement.jacobian_scatter == 0.64);
  REQUIRE(c.parameters.size() == 2);
  CHECK(std::isnan(c.parameters[0].rocks_factor));  // not given for kn
  CHECK(c.parameters[1].rocks_factor == 12.8);
  HtmlReport r("t");
  add_campaign_overview(r, c, "");
  const std::string html = well_formed_html(r);
  CHECK(html.find("a plane through the 23 evaluations within 0.3 coded units") != std::string::npos);
  CHECK(html.find("by 0.64 target standard errors") != std::string::npos);
  CHECK(html.find("<td class=\"num\">12.8</td><td>active: the 5-run design") != std::string::npos);
  // The fixture, from before these fields, reads as before: no note, a dash in the column.
  const CampaignView old = read_campaign(kFixture);
  CHECK(old.refinement.jacobian_method.empty());
  CHECK(std::isnan(old.parameters[1].rocks_factor));
}

TEST_CASE("campaign reader: the result as the minimum of the targets' planes, used or refused with its reason") {
  test::TempDir dir("campaign_surface");
  auto with_surface = [&](const std::string& name, const std::string& surface) {
    return mutated(dir.path / name, "\"history\": [",
                   "\"validation\": {\"ran\": true, \"tests_per_candidate\": 32, \"candidates\": ["
                   "{\"evaluation\": 32, \"stage\": \"direct search\", \"plan_objective\": 0.00285, "
                   "\"validation_objective\": 0.00097, \"pooled_objective\": 0.001, \"chosen\": true}], \"surface\": " +
                       surface + "}, \"tests_behind_targets\": 64, \"history\": [");
  };
  const CampaignView used = read_campaign(with_surface(
      "used", "{\"computed\": true, \"used\": true, \"reason\": \"\", \"points\": 39, \"tie_break\": 0.0001, "
              "\"scatter_log\": 0.15, \"scatter_objective\": 0.0158, \"predicted_objective\": 2.3e-07, "
              "\"candidate_predicted_objective\": 0.0011, \"pooled_objective\": 0.0036, \"candidate_evaluation\": 32, "
              "\"candidate_pooled_objective\": 0.001}"));
  CHECK(used.validation.surface.present);
  CHECK(used.validation.surface.used);
  CHECK(used.validation.surface.points == 39);
  CHECK(used.validation.surface.pooled_objective == 0.0036);
  CHECK(used.validation.surface.candidate_evaluation == 32);
  HtmlReport r("t");
  add_campaign_search(r, used);
  const std::string html = well_formed_html(r);
  CHECK(html.find("through 39 evaluations of the chosen model") != std::string::npos);
  CHECK(html.find("objective 0.0036 pooled, against the best candidate&#39;s 0.001 (evaluation 32)") != std::string::npos);

  const CampaignView refused = read_campaign(with_surface(
      "refused", "{\"computed\": true, \"used\": false, \"reason\": \"the planes' minimum puts radius_multiplier at an end "
                 "of its range\", \"points\": 74, \"tie_break\": 0.0001, \"scatter_log\": 0.14, \"scatter_objective\": 0.0077, "
                 "\"predicted_objective\": 0.00099, \"candidate_predicted_objective\": 0.002, \"pooled_objective\": null, "
                 "\"candidate_evaluation\": 96, \"candidate_pooled_objective\": 0.000226}"));
  CHECK_FALSE(refused.validation.surface.used);
  CHECK(std::isnan(refused.validation.surface.pooled_objective));
  HtmlReport q("t");
  add_campaign_search(q, refused);
  const std::string note = well_formed_html(q);
  CHECK(note.find("not the minimum of the targets&#39; planes: the planes&#39; minimum puts radius_multiplier at an end of its range.") !=
        std::string::npos);
  CHECK(note.find("through 74 evaluations") == std::string::npos);
  // Older campaigns have no surface.
  CHECK_FALSE(read_campaign(kFixture).validation.surface.present);
}
