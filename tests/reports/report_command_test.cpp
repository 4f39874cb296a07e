#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "calibration/doe/design_csv.hpp"
#include "calibration/labdata/dataset_folder.hpp"
#include "calibration/labdata/spb_synth.hpp"
#include "doe/fractional_factorial.hpp"
#include "reports/report_run.hpp"
#include "tests/reports/chromium.hpp"
#include "tests/reports/xml_check.hpp"

namespace fs = std::filesystem;
using namespace bpmcal;
namespace test = bpmcal::reports::test;

namespace {

struct Run {
  int status;
  std::string out;
};

// Runs `bpmcal ARGS`, stdout and stderr together.
Run bpmcal_cli(const std::string& args) {
  const std::string cmd = std::string(BPMCAL_BINARY) + " " + args + " 2>&1";
  Run r{-1, ""};
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) r.out += buf;
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::size_t count_of(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

// A small synthetic SPB data set (the shipped generator, fewer rocks to stay fast).
fs::path make_dataset(const fs::path& dir, std::uint64_t seed = 20120601, const std::string& name = "dataset") {
  calib::SynthOptions o;
  o.count = 40;
  o.seed = seed;
  o.name = name;
  const calib::SynthResult r = calib::synthesize_dataset(o);
  const fs::path ds = dir / name;
  fs::create_directories(ds);
  calib::write_dataset_folder(r.dataset, ds);
  return ds;
}

// A 2^3 design file with a response column strength_MPa = 13 + 2 A - 1 B + 0.8 AC (+ a small
// deterministic disturbance).
fs::path make_design(const fs::path& dir) {
  const doe::Design d = doe::full_factorial(3);
  const std::vector<doe::Factor> factors = {{"pb_kn", 1e12, 1e14, "Pa_per_m", doe::Scale::log, 2},
                                            {"pb_sigma", 5e6, 5e7, "Pa", doe::Scale::log, 2},
                                            {"friction", 0.3, 0.7, "", doe::Scale::linear, 2}};
  std::istringstream in(calib::write_design_csv(d, factors, {"test design"}));
  std::string line, text;
  bool header = false;
  int row = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') {
      text += line + "\n";
      continue;
    }
    if (!header) {
      text += line + ",strength_MPa\n";
      header = true;
      continue;
    }
    // Columns: std_order, run_order, block, point_type, then the coded values.
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    const double A = std::stod(cells[4]), B = std::stod(cells[5]), C = std::stod(cells[6]);
    const double y = 13 + 2 * A - 1 * B + 0.8 * A * C + 0.02 * std::sin(1.3 * ++row);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4f", y);
    text += line + "," + buf + "\n";
  }
  const fs::path p = dir / "design.csv";
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST_CASE("bpmcal report: bad input gives one line, exit 2, and no report") {
  test::TempDir dir("report-cli-errors");
  const fs::path out = dir.path / "out";
  Run r = bpmcal_cli("report " + out.string());
  CHECK(r.status == 2);
  CHECK(r.out.find("nothing to report") != std::string::npos);
  r = bpmcal_cli("report " + out.string() + " --dataset " + (dir.path / "missing").string());
  CHECK(r.status == 2);
  CHECK(r.out.find("missing") != std::string::npos);
  const fs::path design = make_design(dir.path);
  r = bpmcal_cli("report " + out.string() + " --design " + design.string());
  CHECK(r.status == 2);
  CHECK(r.out.find("--response") != std::string::npos);
  r = bpmcal_cli("report " + out.string() + " --design " + design.string() + " --response nope_MPa");
  CHECK(r.status == 2);
  CHECK(r.out.find("nope_MPa") != std::string::npos);
  CHECK(std::count(r.out.begin(), r.out.end(), '\n') == 1);  // one line
  CHECK_FALSE(fs::exists(out / "report.html"));
  r = bpmcal_cli("report " + out.string() + " --simulated " + design.string());
  CHECK(r.status == 2);
  CHECK(r.out.find("needs --dataset") != std::string::npos);
  // OUTDIR that is a file.
  std::ofstream(dir.path / "afile") << "x";
  r = bpmcal_cli("report " + (dir.path / "afile").string() + " --design " + design.string() + " --response strength_MPa");
  CHECK(r.status == 2);
  CHECK(r.out.find("not a folder") != std::string::npos);
}

TEST_CASE("bpmcal report on a data set and a design: complete, self-contained, reproducible, renders") {
  test::TempDir dir("report-cli");
  const fs::path ds = make_dataset(dir.path), design = make_design(dir.path);
  const fs::path out = dir.path / "out";
  const std::string args = "report " + out.string() + " --dataset " + ds.string() + " --design " +
                           design.string() + " --response strength_MPa --title 'Test report'";
  const Run r = bpmcal_cli(args);
  INFO(r.out);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("report.html") != std::string::npos);
  const std::string html = test::read_all(out / "report.html");
  const auto check = test::check_xml(html, true);
  INFO(check.error.value_or(""));
  REQUIRE_FALSE(check.error);
  // Data set: Weibull, histogram, Fc-D, Fc-m, curves; DoE 2^3: Pareto, half-normal, main
  // effects, interactions (3 pairs), surface.
  const int svgs = check.elements.at("svg");
  CHECK(svgs == 5 + 6 + 1);
  CHECK(html.find("Test report") != std::string::npos);
  CHECK(html.find("Weibull plot of strength") != std::string::npos);
  CHECK(html.find("Pareto chart of standardised effects") != std::string::npos);
  CHECK(html.find("Fitted response surface") != std::string::npos);
  CHECK(count_of(html, "http://") == count_of(html, "http://www.w3.org/2000/svg"));
  CHECK(check.elements.count("script") == 0);
  // Same inputs, same bytes.
  const Run again = bpmcal_cli(args);
  REQUIRE(again.status == 0);
  CHECK(test::read_all(out / "report.html") == html);

  if (!fs::exists(test::kChromium)) {
    FAIL("headless Chromium not found at /usr/bin/chromium: install Debian's chromium package "
         "(scripts/install_deps.sh does) — this test renders the HTML report in a real browser");
  }
  const test::Rendering shot = test::render_in_chromium(out / "report.html", dir.path);
  INFO(shot.log.substr(0, 4000));
  REQUIRE(shot.status == 0);
  CHECK(test::png_size(shot.png) == std::pair<unsigned, unsigned>{1200, 3000});
  CHECK(shot.png.size() > 150000);
  CHECK(count_of(shot.dom, "<svg") == static_cast<std::size_t>(svgs));
  CHECK(test::page_problems(shot.log).empty());
  // The rendered figures carry their titles (text drawn, not just elements present).
  for (const char* title : {"Weibull plot of strength", "Critical force against height", "Half-normal plot of effects"}) {
    CHECK(shot.dom.find(title) != std::string::npos);
  }
}

TEST_CASE("bpmcal report --simulated compares two data sets of the same format") {
  test::TempDir dir("report-cli-compare");
  const fs::path lab = make_dataset(dir.path, 20120601, "lab"), sim = make_dataset(dir.path, 77, "virtual");
  const fs::path out = dir.path / "out";
  const Run r = bpmcal_cli("report " + out.string() + " --dataset " + lab.string() + " --simulated " + sim.string());
  INFO(r.out);
  REQUIRE(r.status == 0);
  const std::string html = test::read_all(out / "report.html");
  const auto check = test::check_xml(html, true);
  REQUIRE_FALSE(check.error);
  // Comparison (Weibull, ECDF, curves) + 5 figures for each data set.
  CHECK(check.elements.at("svg") == 3 + 5 + 5);
  CHECK(html.find("Measured against simulated: lab / virtual") != std::string::npos);
  CHECK(html.find("Two-sample KS distance") != std::string::npos);
}
