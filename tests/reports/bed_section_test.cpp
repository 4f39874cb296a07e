// The bed part of a report: a hand-made `bpmcal bed` output folder and a lab record with known
// numbers; the figures must carry exactly those numbers (at the pixels the axes map them to) and
// the table the values derived by hand.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "calibration/labdata/bed_dataset.hpp"
#include "calibration/util/input_error.hpp"
#include "reports/bed_section.hpp"
#include "reports/number_format.hpp"
#include "reports/report_run.hpp"
#include "tests/reports/bed_fixture.hpp"
#include "tests/reports/xml_check.hpp"

using namespace bpmcal;
using namespace bpmcal::reports;
namespace fs = std::filesystem;
using test::record;
using test::sim_folder;
using test::write_set;
using test::put;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("bpmcal_bed_report_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string px(double v) { return format_px(v); }

}  // namespace

TEST_CASE("bed report: the figures carry the folder's numbers at their pixels") {
  const fs::path root = scratch("figures");
  const fs::path sim = sim_folder(root);
  const fs::path lab = root / "lab";
  fs::create_directories(lab);
  write_set(lab, "tiny-lab", record("L1", 2000.0));
  const BedView v = read_bed_view(sim, lab, "L1");
  REQUIRE(v.has_lab);
  // Strain = displacement / 40 mm; pressure = F / (pi 0.1^2 / 4) = F / 7.853982e-3 m2.
  REQUIRE(v.sim.strain.size() == 5);
  CHECK(v.sim.strain.back() == Approx(0.1));
  CHECK(v.sim.force_kN.back() == Approx(4.0));
  CHECK(v.sim.pressure_MPa.back() == Approx(4000.0 / 7.853981634e-3 * 1e-6));
  CHECK(v.lab.force_kN.back() == Approx(2.0));
  // The lab record's energy: trapezoid of a ramp to 2 kN over 4 mm = 4 J over 0.2 kg = 20 J/kg;
  // t10 = passing at 2 mm = 10 %.
  CHECK(v.lab_energy_J_kg == Approx(20.0));
  CHECK(v.lab_t10_percent == Approx(10.0));
  CHECK(v.final_t10_percent == Approx(10.0));
  CHECK(v.broken_bonds.back() == 20.0);

  // Force: the simulated end point (10 %, 4 kN) and the measured one (10 %, 2 kN) as path points.
  {
    const Figure f = bed_force_figure(v);
    const std::string svg = f.svg("f");
    REQUIRE_FALSE(test::check_xml(svg, false).error);
    const PlotFrame fr = f.frame();
    CHECK(svg.find("L" + px(fr.x(10.0)) + "," + px(fr.y(4.0))) != std::string::npos);
    CHECK(svg.find("L" + px(fr.x(10.0)) + "," + px(fr.y(2.0))) != std::string::npos);
    CHECK(svg.find("measured (L1)") != std::string::npos);
  }
  // Product: 50 % passing 8 mm for both (the same product), on a log size axis.
  {
    const Figure f = bed_product_figure(v);
    const std::string svg = f.svg("p");
    const PlotFrame fr = f.frame();
    CHECK(svg.find(px(fr.x(8.0)) + "," + px(fr.y(50.0))) != std::string::npos);
    CHECK(svg.find(px(fr.x(2.0)) + "," + px(fr.y(10.0))) != std::string::npos);
    // log axis: 8 mm is halfway between 4 and 16 mm.
    CHECK(fr.x(8.0) == Approx(0.5 * (fr.x(4.0) + fr.x(16.0))));
  }
  // t10 against energy: the simulated points and the lab's single point (20 J/kg, 10 %).
  {
    const Figure f = bed_t10_figure(v);
    const std::string svg = f.svg("t");
    const PlotFrame fr = f.frame();
    CHECK(svg.find("M" + px(fr.x(10.0)) + "," + px(fr.y(2.0)) + "L" + px(fr.x(40.0)) + "," + px(fr.y(10.0))) !=
          std::string::npos);
    CHECK(svg.find(px(fr.x(20.0))) != std::string::npos);
    // The sieved t10 line: (10, 3) to (40, 12).
    CHECK(svg.find("M" + px(fr.x(10.0)) + "," + px(fr.y(3.0)) + "L" + px(fr.x(40.0)) + "," + px(fr.y(12.0))) !=
          std::string::npos);
  }
  // Broken bonds: a staircase 3 -> 5 at 2 ms (time in ms).
  {
    const Figure f = bed_bonds_figure(v);
    const std::string svg = f.svg("b");
    const PlotFrame fr = f.frame();
    CHECK(svg.find("M" + px(fr.x(1.0)) + "," + px(fr.y(3.0)) + "L" + px(fr.x(2.0)) + "," + px(fr.y(3.0)) + "L" +
                   px(fr.x(2.0)) + "," + px(fr.y(5.0))) != std::string::npos);
  }
}

TEST_CASE("bed report: bpmcal report --bed writes a well-formed page with the table") {
  const fs::path root = scratch("page");
  const fs::path sim = sim_folder(root);
  const fs::path lab = root / "lab";
  fs::create_directories(lab);
  write_set(lab, "tiny-lab", record("L1", 2000.0));
  ReportOptions o;
  o.out_dir = root / "report";
  o.bed = sim;
  o.bed_lab = lab;
  const ReportSummary s = run_report(o);
  CHECK(s.figures == 5);
  std::ifstream in(s.file);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string html = ss.str();
  const auto check = test::check_xml(html, true);
  INFO(check.error.value_or(""));
  REQUIRE_FALSE(check.error);
  // Table: bed height 40 mm, mass 200 g, max force 4 vs 2 kN, strain 10 %, energy 40 vs 20 J/kg,
  // t10 10 vs 10 %, 20 broken bonds.
  auto row = [&](const std::string& q, const std::string& sim_v, const std::string& lab_v) {
    const std::string r = "<td>" + q + "</td><td class=\"num\">" + sim_v + "</td><td class=\"num\">" + lab_v + "</td>";
    INFO(r);
    CHECK(html.find(r) != std::string::npos);
  };
  row("Bed height at the contact threshold", "40", "");
  row("Bed mass", "200", "");
  row("Maximum piston force", "4", "2");
  row("Maximum bed strain", "10", "10");
  row("Specific energy", "40", "20");
  row("t10", "10", "10");
  row("Broken bonds", "20", "");
  CHECK(html.find("Product size distribution") != std::string::npos);
  CHECK(html.find("t10 against specific energy") != std::string::npos);
  // Without the simulation's tables: one error naming the file, and no report.
  fs::remove(sim / "t10_energy.csv");
  o.out_dir = root / "report2";
  CHECK_THROWS_WITH(run_report(o), Catch::Contains("t10_energy.csv"));
  CHECK_FALSE(fs::exists(root / "report2" / "report.html"));
  // A lab folder without --bed is refused.
  ReportOptions bad;
  bad.out_dir = root / "report3";
  bad.bed_lab = lab;
  CHECK_THROWS_WITH(run_report(bad), Catch::Contains("--bed"));
}

TEST_CASE("bed report: a campaign with bed targets adds its best bed against the lab record") {
  const fs::path root = scratch("campaign");
  const fs::path lab = root / "lab";
  fs::create_directories(lab);
  write_set(lab, "tiny-lab", record("L1", 2000.0));
  const fs::path plain = root / "plain", with_bed = root / "with-bed";
  const fs::path fixture = fs::path(BPMCAL_SOURCE_DIR) / "tests/reports/data/campaign";
  fs::copy(fixture, plain, fs::copy_options::recursive);
  fs::copy(fixture, with_bed, fs::copy_options::recursive);
  {
    std::ifstream in(with_bed / "calibration.json");
    std::stringstream ss;
    ss << in.rdbuf();
    std::string j = ss.str();
    const std::string at = "\"objective\": 0.000647972357248394,";
    const auto p = j.find(at);
    REQUIRE(p != std::string::npos);
    // The bed object as calibrate writes it (every key; the reader requires them all).
    j.insert(p + at.size(), "\n  \"bed\": {\"spec\": \"bed.toml\", \"dataset\": \"" + lab.string() +
                                "\", \"dataset_sha256\": \"\", \"record\": \"L1\", \"best_dir\": \"best_bed\", "
                                "\"energy_J_kg\": 20, \"measured_t10_percent\": 10, \"simulated_t10_percent\": 10, "
                                "\"energy_reached\": true, \"simulated_energy_J_kg\": 40, \"t10_reference_mm\": 2, "
                                "\"force_distance\": 0.1, \"product_distance\": 0.1, \"broken_bonds\": 20, \"bonds\": 100, "
                                "\"strains\": [], \"measured_force_N\": [], \"simulated_force_N\": [], \"sieves_mm\": [], "
                                "\"measured_passing_percent\": [], \"simulated_passing_percent\": []},");
    put(with_bed / "calibration.json", j);
  }
  const fs::path sim = sim_folder(root);
  fs::copy(sim, with_bed / "best_bed", fs::copy_options::recursive);
  ReportOptions o;
  o.dataset = fs::path(BPMCAL_SOURCE_DIR) / "data/spb/kallered-synthetic";
  o.campaign = plain;
  o.out_dir = root / "r-plain";
  const ReportSummary a = run_report(o);
  o.campaign = with_bed;
  o.out_dir = root / "r-bed";
  const ReportSummary b = run_report(o);
  CHECK(b.figures == a.figures + 5);
  std::ifstream in(b.file);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string html = ss.str();
  REQUIRE_FALSE(test::check_xml(html, true).error);
  CHECK(html.find("Bed test of the best parameter set") != std::string::npos);
  CHECK(html.find("against record L1 of the lab bed data set tiny-lab") != std::string::npos);
  CHECK(html.find("<td>Maximum piston force</td><td class=\"num\">4</td><td class=\"num\">2</td>") != std::string::npos);
}
