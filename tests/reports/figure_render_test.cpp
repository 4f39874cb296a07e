// Every kind of report, rendered in headless Chromium and measured figure by figure
// (figure_probe.hpp): no blank plot, no caption naming a mark the figure lacks, no labels over
// each other or over their bars. A figure that would show nothing is left out with a sentence
// saying why; that sentence is checked too.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "calibration/design_io/design_csv.hpp"
#include "calibration/labdata/dataset_folder.hpp"
#include "calibration/labdata/spb_synth.hpp"
#include "doe/fractional_factorial.hpp"
#include "calibration/calibrate/calibration_result.hpp"
#include "reports/campaign_adapter.hpp"
#include "reports/number_format.hpp"
#include "reports/posterior_section.hpp"
#include "reports/report_run.hpp"
#include "tests/reports/bed_fixture.hpp"
#include "tests/reports/chromium.hpp"
#include "tests/reports/figure_probe.hpp"
#include "tests/reports/report_inputs.hpp"

namespace fs = std::filesystem;
using namespace bpmcal;
namespace test = bpmcal::reports::test;

namespace {

const fs::path kCampaign = fs::path(BPMCAL_SOURCE_DIR) / "tests/reports/data/campaign";

// A 2^4 design with a response strength_MPa = 13 + 2 A - B + 0.8 AC - 0.3 D (+ a small
// deterministic disturbance): a Pareto chart with bars of very different lengths.
fs::path design_file(const fs::path& dir) {
  const std::vector<doe::Factor> factors = {{"pb_kn", 1e12, 1e14, "Pa_per_m", doe::Scale::log, 2},
                                            {"pb_sigma", 5e6, 5e7, "Pa", doe::Scale::log, 2},
                                            {"friction", 0.3, 0.7, "", doe::Scale::linear, 2},
                                            {"damping", 0.05, 0.3, "", doe::Scale::linear, 2}};
  return test::design_with_response(dir, factors, "render test design", [](const std::vector<double>& x, int row) {
    return 13 + 2 * x[0] - x[1] + 0.8 * x[0] * x[2] - 0.3 * x[3] + 0.05 * std::sin(1.3 * row);
  });
}

// The fixture campaign with its surrogates replaced by constants, as the main job's campaign
// writes them when no quadratic or linear fit predicts (r2_pred 0): every surface would be flat.
fs::path constant_surrogate_campaign(const fs::path& dir) {
  fs::copy(kCampaign, dir, fs::copy_options::recursive);
  nlohmann::json j = nlohmann::json::parse(test::read_all(dir / "calibration.json"));
  for (auto& s : j["fitting"]["surrogates"]) {
    const double c = s["terms"][0]["coef"].get<double>();
    s["terms"] = nlohmann::json::array({{{"term", "1"}, {"powers", {0, 0}}, {"coef", c}}});
    s["r2"] = 0.0;
    s["r2_pred"] = 0.0;
    s["points"] = 14;
    s["order"] = "constant";
  }
  std::ofstream(dir / "calibration.json") << j.dump(1);
  return dir;
}

// Renders the report and checks every figure; returns the HTML for further checks.
std::string check_every_figure(const reports::ReportOptions& o, const fs::path& work) {
  const reports::ReportSummary s = reports::run_report(o);
  if (!fs::exists(test::kChromium)) FAIL("headless Chromium not found at /usr/bin/chromium: install Debian's chromium package");
  const test::ProbeRun run = test::probe_report(s.file, work);
  INFO(run.rendering.log.substr(0, 3000));
  REQUIRE(run.finished);
  CHECK(static_cast<int>(run.figures.size()) == s.figures);
  for (const auto& f : run.figures) {
    INFO(f.id << " \"" << f.title << "\": " << f.caption);
    std::string all;
    for (const auto& p : test::figure_problems(f)) all += p + "\n";
    CHECK(all == "");
  }
  return test::read_all(s.file);
}

}  // namespace

TEST_CASE("rendered calibration report: every figure shows data, its caption names only what it draws, no label overlaps") {
  test::TempDir dir("render-campaign");
  reports::ReportOptions o;
  o.campaign = kCampaign;
  o.dataset = test::synthetic_dataset(dir.path, "lab");
  o.out_dir = dir.path / "out";
  const std::string html = check_every_figure(o, dir.path / "probe");
  // The fixture's surrogates do not predict (R²_pred -3.06 and -124): their surfaces are left
  // out, and the page says so.
  CHECK(html.find("figure left out") != std::string::npos);
  CHECK(html.find("Surrogate of mean_strength</title>") == std::string::npos);
  // The best/ set is virtual: its section carries none of the reconstruction's texts.
  const auto at = html.rfind("Data set: virtual-spb");  // the heading, after the contents
  REQUIRE(at != std::string::npos);
  const std::string virt = html.substr(at, html.find("<h2", at + 1) - at);
  CHECK(virt.find("This data set is virtual") != std::string::npos);
  CHECK(virt.find("thesis states") == std::string::npos);
  CHECK(virt.find("manually pumped") == std::string::npos);
}

TEST_CASE("rendered calibration report: constant surrogates give no flat surfaces, a sentence instead") {
  test::TempDir dir("render-constant");
  reports::ReportOptions o;
  o.campaign = constant_surrogate_campaign(dir.path / "campaign");
  o.dataset = test::synthetic_dataset(dir.path, "lab");
  o.out_dir = dir.path / "out";
  const std::string html = check_every_figure(o, dir.path / "probe");
  CHECK(html.find("Surrogate objective over") == std::string::npos);
  CHECK(html.find("the surrogate does not predict") != std::string::npos);
}

TEST_CASE("rendered data-set and DoE report: every figure shows data, honest captions, no label overlaps") {
  test::TempDir dir("render-dataset");
  reports::ReportOptions o;
  o.dataset = test::synthetic_dataset(dir.path, "kallered-like", 60);
  o.simulated = kCampaign / "best";
  o.design = design_file(dir.path);
  o.responses = {"strength_MPa"};
  o.out_dir = dir.path / "out";
  check_every_figure(o, dir.path / "probe");
}

TEST_CASE("rendered bed report: every figure shows data, honest captions, no label overlaps") {
  test::TempDir dir("render-bed");
  const fs::path sim = test::sim_folder(dir.path);
  const fs::path lab = dir.path / "lab";
  fs::create_directories(lab);
  test::write_set(lab, "tiny-lab", test::record("L1", 2000.0));
  reports::ReportOptions o;
  o.bed = sim;
  o.bed_lab = lab;
  o.out_dir = dir.path / "out";
  check_every_figure(o, dir.path / "probe");
}

namespace {

// The fixture campaign with a posterior and a prediction check written into its calibration.json
// by the calibration's own writer: kn's 95 % interval over the second quarter of its (log) range,
// sigma_c's over 0.6 to 0.9 of it; a prediction check with one verdict of each kind.
fs::path posterior_campaign(const fs::path& dir) {
  fs::copy(kCampaign, dir, fs::copy_options::recursive);
  calib::CalibrationResult r = calib::read_calibration_json(dir / "calibration.json");
  calib::PosteriorSection& p = r.posterior;
  p.present = p.ran = true;
  p.samples = 4000;
  p.acceptance_rate = 0.31;
  p.max_r_hat = 1.02;
  p.floor_max_r_hat = 1.017;
  p.added_evaluations = 12;
  p.emulators = {{"mean_strength", 40, 0.95, 36, 0.96, 0.55}, {"median_compression", 40, 0.62}};
  p.combinations = {{"strength", "sigma_c^1 x kn^0.4 = 1e8 (95 %: 9e7 .. 1.1e8), +-11 %", {{"sigma_c", 1.0}, {"kn", 0.4}}, {},
                     1e8, 9e7, 1.1e8, 0.11, 0.083}};
  const double kn_lo = 2e12 * std::pow(10.0, 0.25), kn_hi = 2e12 * std::pow(10.0, 0.5);
  const double s_lo = 2e7 * std::pow(10.0, 0.6), s_hi = 2e7 * std::pow(10.0, 0.9);
  p.parameters = {{"kn", "N/m3", std::sqrt(kn_lo * kn_hi), kn_lo, kn_hi, 0.25, false},
                  {"sigma_c", "Pa", std::sqrt(s_lo * s_hi), s_lo, s_hi, 0.3, false}};
  p.correlation = {{1.0, -0.6}, {-0.6, 1.0}};
  p.directions = {{"sigma_c^1 x kn^0.4 to +-6 %", {{"sigma_c", 1.0}, {"kn", 0.4}}, 0.06, 0.1, false},
                  {"kn^1 x sigma_c^-0.2 to +-40 %", {{"kn", 1.0}, {"sigma_c", -0.2}}, 0.4, 0.7, true}};
  p.information_targets = {"mean_strength", "median_compression"};
  p.sensitivity = {{0.5, 3.0}, {2.0, 0.4}};
  p.variance_reduction = {{0.1, 0.9}, {0.7, 0.05}};
  calib::PredictionCheck& q = r.prediction;
  q.present = q.ran = true;
  q.seed = "2014";
  q.tests = 160;
  q.valid = 160;
  q.broken = 150;
  // Undecided, 446 rocks would decide (prediction_check_test's hand case); fails; undecided with
  // the lab's error alone too large (1.645 x 0.115 > the margin 0.05); passes.
  q.comparisons = {calib::compare_values("mean_strength", "Pa", 0.05, 100e6, 0.2e6, 112, 103e6, 2e6, 160),
                   calib::compare_values("weibull_modulus", "-", 0.15, 2.5, 0.01, 116, 3.0, 0.01, 160),
                   calib::compare_values("median_compression", "-", 0.20, 0.04, 0.004, 112, 0.046, 0.001, 150),
                   calib::compare_values("specific_energy", "J/kg", 0.15, 100, 1, 112, 102, 1, 160)};
  q.verdict = "fails";
  calib::write_calibration_json(dir / "calibration.json", r);
  return dir;
}

}  // namespace

TEST_CASE("rendered calibration report with a posterior and a prediction check: its figure shows the intervals") {
  test::TempDir dir("render-posterior");
  reports::ReportOptions o;
  o.campaign = posterior_campaign(dir.path / "campaign");
  o.dataset = test::synthetic_dataset(dir.path, "lab");
  o.out_dir = dir.path / "out";
  const std::string html = check_every_figure(o, dir.path / "probe");
  CHECK(html.find("Posterior and prediction") != std::string::npos);
  CHECK(html.find("Posterior 95 % intervals within the ranges</title>") != std::string::npos);
  // The intervals' ends at their shares of the log ranges: 0.25 and 0.5 for kn, 0.6 and 0.9 for sigma_c.
  const reports::CampaignView view = reports::read_campaign(*o.campaign);
  CHECK(reports::range_share(*view.parameter("kn"), view.posterior.parameters[0].lower95) == Approx(0.25).epsilon(1e-12));
  CHECK(reports::range_share(*view.parameter("kn"), view.posterior.parameters[0].upper95) == Approx(0.5).epsilon(1e-12));
  CHECK(reports::range_share(*view.parameter("sigma_c"), view.posterior.parameters[1].upper95) == Approx(0.9).epsilon(1e-12));
  const auto f = reports::posterior_interval_figure(view);
  REQUIRE(f);
  const reports::PlotFrame fr = f->frame();
  const std::string svg = f->svg("t");
  // kn (the first row, at the top: y = 2) from 0.25 to 0.5 of the range.
  const std::string want = "M" + reports::format_px(fr.x(0.25)) + "," + reports::format_px(fr.y(2.0)) + "L" +
                           reports::format_px(fr.x(0.5)) + "," + reports::format_px(fr.y(2.0));
  INFO(want);
  CHECK(svg.find(want) != std::string::npos);
  // The prediction table: the verdicts as computed, with what would decide the undecided ones.
  CHECK(html.find("Prediction on unseen rocks") != std::string::npos);
  CHECK(html.find("Overall: fails.") != std::string::npos);
  CHECK(html.find("own error is too large, more lab rocks") != std::string::npos);
  CHECK(html.find("undecided: 446 virtual rocks would decide") != std::string::npos);
  CHECK(html.find(">passes<") != std::string::npos);
  CHECK(html.find(">fails<") != std::string::npos);
  // The emulator below 0.9 is flagged; the unidentified combination too.
  CHECK(html.find("sigma_c^1 x kn^0.4 to +-6 %") != std::string::npos);
  // The fitted independent part of the noise, and the combination beside the lab's floor; a
  // campaign without them (the second emulator) shows a dash.
  CHECK(html.find(">55<") != std::string::npos);
  CHECK(html.find("Lab&#39;s floor") != std::string::npos);
  CHECK(html.find("<td class=\"num\">11</td><td class=\"num\">8.3</td>") != std::string::npos);
  CHECK(html.find(">8.3<") != std::string::npos);
  CHECK(html.find("The floor&#39;s own sampler: largest R-hat 1.017.") != std::string::npos);
  CHECK(html.find(">–<") != std::string::npos);
}
