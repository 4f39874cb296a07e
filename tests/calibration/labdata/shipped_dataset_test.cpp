// The shipped reference data set data/spb/kallered-synthetic: regenerated bit for bit, and it
// honours what the thesis states (section 5.1, 5.2.1).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "calibration/labdata/dataset_checks.hpp"
#include "calibration/labdata/dataset_folder.hpp"
#include "calibration/labdata/dataset_statistics.hpp"
#include "calibration/labdata/hiramatsu_oka.hpp"
#include "labdata_test_util.hpp"

using namespace bpmcal::calib;
using namespace labdata_test;
namespace fs = std::filesystem;

namespace {
const fs::path kShipped = fs::path(BPMCAL_SOURCE_DIR) / "data/spb/kallered-synthetic";
}

// The folder regenerates bit for bit from the command its dataset.toml records (relative to the
// source root); README.md and SOURCES.md are written by people and left out.
static void check_regenerates(const fs::path& folder, const std::string& relative) {
  REQUIRE(fs::exists(folder / "dataset.toml"));
  const Dataset ds = read_dataset_folder(folder);
  std::string command;
  for (const auto& [k, v] : ds.info.generator)
    if (k == "command") command = v;
  const std::string prefix = "bpmcal data synth ", out_flag = " --out " + relative;
  REQUIRE(command.rfind(prefix, 0) == 0);
  REQUIRE(command.size() > out_flag.size());
  REQUIRE(command.substr(command.size() - out_flag.size()) == out_flag);
  const std::string args = command.substr(prefix.size(), command.size() - prefix.size() - out_flag.size());
  TempDir tmp("regen");
  const auto r = run_cli("data synth " + args + " --out " + tmp.str("ks"));
  INFO(r.output);
  REQUIRE(r.status == 0);
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(folder)) {
    if (!e.is_regular_file() || e.path().filename() == "README.md" || e.path().filename() == "SOURCES.md") continue;
    const fs::path rel = fs::relative(e.path(), folder);
    INFO(rel.string());
    REQUIRE(fs::exists(tmp.path / "ks" / rel));
    CHECK(read_text(e.path()) == read_text(tmp.path / "ks" / rel));
    ++files;
  }
  CHECK(files == 2 + 116);
  int regenerated = 0;
  for (const auto& e : fs::recursive_directory_iterator(tmp.path / "ks")) regenerated += e.is_regular_file() ? 1 : 0;
  CHECK(regenerated == files);
}

TEST_CASE("Shipped SPB data set regenerates bit-identically from its recorded command", "[labdata]") {
  check_regenerates(kShipped, "data/spb/kallered-synthetic");
}

TEST_CASE("The curve-model-2 reconstruction regenerates bit-identically and keeps the thesis's figures", "[labdata]") {
  const fs::path curves = fs::path(BPMCAL_SOURCE_DIR) / "data/spb/kallered-synthetic-curves";
  check_regenerates(curves, "data/spb/kallered-synthetic-curves");
  const Dataset ds = read_dataset_folder(curves);
  CHECK(ds.records.size() == 116);  // thesis 5.1
  const DatasetAnalysis an = analyse_dataset(ds, analysis_options_for(ds.info));
  CHECK(an.errors == 0);
  CHECK(an.warnings == 0);
  const DatasetStatistics st = dataset_statistics(an);
  CHECK(st.strength_Pa.mean == Approx(13.29e6).epsilon(0.005));  // thesis 5.1: 13.29 MPa
}

TEST_CASE("Shipped SPB data set honours the thesis", "[labdata]") {
  const Dataset ds = read_dataset_folder(kShipped);
  CHECK(ds.info.synthetic);
  CHECK(ds.records.size() == 116);                   // thesis 5.1
  CHECK(ds.info.density_kg_m3 == 2630.0);            // thesis: 2630 kg/m3
  CHECK(ds.info.contact_threshold_N == 50.0);        // height at 50 N
  CHECK(ds.info.compression_limit == 0.10);          // compressed 10 %
  const DatasetAnalysis an = analyse_dataset(ds, analysis_options_for(ds.info));
  CHECK(an.errors == 0);
  CHECK(an.warnings == 0);
  const DatasetStatistics st = dataset_statistics(an);
  // Mean Hiramatsu-Oka strength of the broken rocks, 13.29 MPa (thesis 5.1) to its precision.
  CHECK(std::fabs(st.strength_Pa.mean * 1e-6 - 13.29) < 0.005);
  CHECK(st.censored >= 1);                            // most but not all rocks break
  CHECK(st.broken >= 100);
  CHECK(st.sequential >= 10);                         // single and sequential fracture
  CHECK(st.single >= 10);
  CHECK(st.strength_Pa.sd / st.strength_Pa.mean > 0.3);  // strongly scattered
  int crumbled = 0;
  for (const auto& r : ds.records) crumbled += r.notes.find("crumbles=0") == std::string::npos;
  CHECK(crumbled >= 10);
  for (const auto& r : an.records) {
    if (!r.usable || r.censored) continue;
    CHECK(r.breakage.compression_at_break <= 0.10);
    CHECK(r.breakage.compression_at_break >= 0.005);
  }
  // About 8 kN for a 23 mm rock at the mean strength (thesis 5.2.1).
  CHECK(hiramatsu_oka_force(st.strength_Pa.mean, 0.023) == Approx(8000).epsilon(0.02));
  // The staircase: the force relaxes between strokes in every record (many small drops).
  int with_steps = 0;
  for (const auto& r : an.records) with_steps += r.breakage.precursor_drops >= 2;
  CHECK(with_steps > 58);
}

TEST_CASE("bpmcal data stats prints the mean strength 13.29 MPa of the shipped set", "[labdata]") {
  const auto r = run_cli("data stats " + kShipped.string());
  INFO(r.output);
  CHECK(r.status == 0);
  CHECK(r.output.find("mean strength 13.29 MPa") != std::string::npos);
  const auto j = run_cli("data stats --json " + kShipped.string());
  CHECK(j.status == 0);
  CHECK(j.output.find("\"format\": \"bpmcal-spb-stats\"") != std::string::npos);
  CHECK(j.output.find("\"weibull\": {") != std::string::npos);
  TempDir tmp("stats_out");
  const auto w = run_cli("data stats " + kShipped.string() + " --out " + tmp.str("s.json") + " --weibull-csv " + tmp.str("w.csv"));
  CHECK(w.status == 0);
  const std::string table = read_text(tmp.path / "w.csv");
  CHECK(table.rfind("order,strength_MPa,adjusted_rank,median_rank,", 0) == 0);
  CHECK(std::count(table.begin(), table.end(), '\n') == 1 + 112);  // header + one row per broken rock
  CHECK(read_text(tmp.path / "s.json") == j.output);
  const auto c = run_cli("data check " + kShipped.string());
  CHECK(c.status == 0);
  CHECK(c.output.find("0 errors, 0 warnings") != std::string::npos);
}
