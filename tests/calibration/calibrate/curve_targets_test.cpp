// The curve-feature targets (secant_stiffness, tangent_stiffness, specific_energy, curve_shape):
// read from a spec, computed on virtual outcomes by the same code as on lab records, carried
// through the campaign store's outcome array, and an older store refused.
#include <algorithm>
#include <catch2/catch.hpp>

#include <sqlite3.h>

#include <filesystem>
#include <fstream>

#include "calibration/calibrate/calibration_spec.hpp"
#include "calibration/calibrate/calibration_targets.hpp"
#include "calibration/calibrate/campaign_store.hpp"
#include "calibration/labdata/dataset_checks.hpp"
#include "calibration/labdata/spb_synth.hpp"
#include "calibration/util/input_error.hpp"

using namespace bpmcal;
using namespace bpmcal::calib;
namespace fs = std::filesystem;

namespace {

const std::string kRoot = BPMCAL_SOURCE_DIR;

// A small batch of generator records standing in for virtual tests' records.
Dataset batch(int n) {
  SynthOptions o;
  o.count = n;
  o.curve_model = 2;
  Dataset ds;
  for (int i = 0; i < n; ++i) ds.records.push_back(synth_record(o, i, 1.0, nullptr));
  return ds;
}

// The records as the virtual SPB test hands them to the calibration (outcome_of), and back
// through the campaign store's positional array.
std::vector<TestOutcome> outcomes_of(const Dataset& ds, const DetectionOptions& det) {
  std::vector<TestOutcome> v;
  for (const auto& r : ds.records) {
    SpbResult res;
    res.record = r;
    res.press.contact = true;
    res.press.height_m = r.height_m;
    res.mass_kg = r.mass_kg;
    v.push_back(TestOutcome::from_array(outcome_of(res, det).to_array()));
  }
  return v;
}

}  // namespace

TEST_CASE("a spec weighting the curve targets reads them, the shipped default weights none") {
  const fs::path dir = fs::temp_directory_path() / "bpmcal_curve_targets_test";
  fs::create_directories(dir);
  const fs::path f = dir / "curve.toml";
  std::ofstream(f) << "name = \"t\"\ndataset = \"" << kRoot << "/data/spb/kallered-synthetic\"\nbase = \"" << kRoot
                   << "/data/calibration/base.toml\"\n[plan]\nclusters = [\"" << kRoot
                   << "/data/clusters/coarse_rock_1.xyzr\"]\ntests = 4\n[parameters]\n"
                   << "kn = { low = 3e12, high = 1e14, scale = \"log\" }\n"
                   << "[targets]\nmean_strength = 1.0\nsecant_stiffness = 0.5\ntangent_stiffness = 0.25\n"
                   << "specific_energy = 0.2\ncurve_shape = 0.1\n";
  const CalibrationSpec s = read_calibration_spec(f);
  REQUIRE(s.targets.size() == 5);
  auto weight = [&](TargetKind k) {  // the reader keeps the table's (sorted) key order
    for (const auto& t : s.targets)
      if (t.kind == k) return t.weight;
    return -1.0;
  };
  CHECK(weight(TargetKind::mean_strength) == 1.0);
  CHECK(weight(TargetKind::secant_stiffness) == 0.5);
  CHECK(weight(TargetKind::tangent_stiffness) == 0.25);
  CHECK(weight(TargetKind::specific_energy) == 0.2);
  CHECK(weight(TargetKind::curve_shape) == 0.1);
  CHECK(std::string(target_units(TargetKind::specific_energy)) == "J/kg");
  const CalibrationSpec d = read_calibration_spec(kRoot + "/data/calibration/default.toml");
  for (const auto& t : d.targets) {
    CHECK(t.kind != TargetKind::secant_stiffness);
    CHECK(t.kind != TargetKind::tangent_stiffness);
    CHECK(t.kind != TargetKind::specific_energy);
    CHECK(t.kind != TargetKind::curve_shape);
  }
}

TEST_CASE("a curve target's achieved value on a virtual batch is the feature statistic of the same records") {
  const Dataset ds = batch(24);
  const AnalysisOptions aopt = analysis_options_for(ds.info);
  const DatasetAnalysis an = analyse_dataset(ds, aopt);
  // The lab-data path: the records' features as `bpmcal data stats` summarises them.
  std::vector<CurveFeatures> lab;
  for (const auto& r : an.records)
    if (r.usable && !r.censored) lab.push_back(r.curve);
  const CurveFeatureSummary truth = summarize_curve_features(lab);
  REQUIRE(truth.rocks >= 20);

  const StrengthSample sim = sample_of(outcomes_of(ds, aopt.detection));
  const StrengthSample measured = sample_of(analyse_dataset(batch(30), aopt));  // a larger batch as the lab's
  const TargetEvaluation e = evaluate_targets(measured, sim,
                                              {{TargetKind::secant_stiffness, 1.0},
                                               {TargetKind::tangent_stiffness, 1.0},
                                               {TargetKind::specific_energy, 1.0},
                                               {TargetKind::curve_shape, 1.0}});
  REQUIRE(e.complete);
  // The stiffnesses by their means (calibration_targets.cpp, curve_mean: a decade's spread with
  // few rocks near the middle), the energy by its median.
  CHECK(e.rows[0].achieved == truth.secant_stiffness_Pa.mean);
  CHECK(e.rows[1].achieved == truth.tangent_stiffness_Pa.mean);
  CHECK(e.rows[2].achieved == truth.specific_energy_J_per_kg.median);
  CHECK(e.rows[3].achieved == truth.shape[1].mean);
  // The residual is relative, its error the two batches' bootstrap errors combined.
  CHECK(e.rows[0].residual == Approx((truth.secant_stiffness_Pa.mean - measured.curve.secant_stiffness_Pa.mean) /
                                     measured.curve.secant_stiffness_Pa.mean));
  CHECK(e.rows[0].se == Approx(std::hypot(truth.secant_stiffness_Pa.mean_se, measured.curve.secant_stiffness_Pa.mean_se) /
                               measured.curve.secant_stiffness_Pa.mean));
  // Sanity of the values themselves: an apparent modulus of tens to thousands of MPa, energies
  // of a few J/kg, and a loading curve between Hertzian-with-seating and linear at mid-way.
  CHECK(truth.secant_stiffness_Pa.median > 1e7);
  CHECK(truth.secant_stiffness_Pa.median < 1e10);
  CHECK(truth.shape[1].mean > 0.2);
  CHECK(truth.shape[1].mean < 0.6);
}

TEST_CASE("the campaign store refuses to resume a store whose outcome fields are not this build's") {
  const fs::path f = fs::temp_directory_path() / "bpmcal_store_schema_test.sqlite";
  auto clean = [&] {
    for (const char* x : {"", "-wal", "-shm"}) fs::remove(f.string() + x);
  };
  auto set_schema = [&](const char* sql) {
    sqlite3* db = nullptr;
    REQUIRE(sqlite3_open(f.c_str(), &db) == SQLITE_OK);
    REQUIRE(sqlite3_exec(db, sql, nullptr, nullptr, nullptr) == SQLITE_OK);
    sqlite3_close(db);
  };
  auto refusal = [&] {
    try {
      CampaignStore s(f, "spec-A", true);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("resumed");
  };
  clean();
  { CampaignStore s(f, "spec-A", false); }
  { CampaignStore s(f, "spec-A", true); }  // this build's own store resumes
  // A store of a bpmcal that did not name the fields (positional, 14 fields before the curve features).
  set_schema("DELETE FROM meta WHERE key = 'outcome_schema'");
  CHECK(refusal().find("records no names for its test outcomes") != std::string::npos);
  // A store whose fields differ from the first differing one on.
  set_schema("INSERT INTO meta(key, value) VALUES('outcome_schema', 'valid,broken,height_m,rock_mass_kg,force_N')");
  CHECK(refusal().find("first difference at 'critical_force_N'") != std::string::npos);
  // A store from before the rock's mass was its envelope's (the spheres' mass, ~65 % of it).
  set_schema("DELETE FROM meta WHERE key = 'outcome_schema'");
  set_schema("INSERT INTO meta(key, value) VALUES('outcome_schema', 'valid,broken,height_m,mass_kg,critical_force_N')");
  CHECK(refusal().find("first difference at 'rock_mass_kg'") != std::string::npos);
  clean();
}

TEST_CASE("test outcomes travel by named fields: every field once, and a round trip is exact") {
  std::vector<std::string> names;
  for (const auto& f : outcome_fields()) names.emplace_back(f.name);
  std::vector<std::string> sorted = names;
  std::sort(sorted.begin(), sorted.end());
  CHECK(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end());
  CHECK(outcome_schema().rfind("valid,broken,height_m,", 0) == 0);
  std::array<double, TestOutcome::kFields> a{};
  for (std::size_t k = 0; k < a.size(); ++k) a[k] = k < 2 || k == 14 ? 1.0 : 0.5 + static_cast<double>(k);
  a[22] = 3.0;  // a count of load drops
  CHECK(TestOutcome::from_array(a).to_array() == a);
}
