#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

#include "calibration/util/input_error.hpp"
#include "calibration/labdata/dataset_folder.hpp"
#include "calibration/labdata/dataset_import.hpp"
#include "calibration/labdata/hdf5_bundle.hpp"
#include "calibration/labdata/spb_synth.hpp"
#include "labdata_test_util.hpp"

using namespace bpmcal::calib;
using namespace labdata_test;
namespace fs = std::filesystem;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void require_same(const Dataset& a, const Dataset& b) {
  CHECK(a.info.name == b.info.name);
  CHECK(a.info.description == b.info.description);
  CHECK(a.info.synthetic == b.info.synthetic);
  CHECK(a.info.rock == b.info.rock);
  CHECK(same_bits(a.info.density_kg_m3, b.info.density_kg_m3));
  CHECK(a.info.provenance == b.info.provenance);
  CHECK(a.info.rig == b.info.rig);
  CHECK(same_bits(a.info.contact_threshold_N, b.info.contact_threshold_N));
  CHECK(same_bits(a.info.compression_limit, b.info.compression_limit));
  CHECK(same_bits(a.info.sample_rate_Hz, b.info.sample_rate_Hz));
  CHECK(a.info.notes == b.info.notes);
  CHECK(a.info.generator == b.info.generator);
  REQUIRE(a.records.size() == b.records.size());
  for (std::size_t i = 0; i < a.records.size(); ++i) {
    const SpbRecord &x = a.records[i], &y = b.records[i];
    CHECK(x.id == y.id);
    CHECK(same_bits(x.mass_kg, y.mass_kg));
    CHECK(same_bits(x.height_m, y.height_m));
    CHECK(same_bits(x.gap0_m, y.gap0_m));
    CHECK(same_bits(x.critical_force_N, y.critical_force_N));
    CHECK(x.broken == y.broken);
    CHECK(x.mode == y.mode);
    CHECK(x.notes == y.notes);
    REQUIRE(x.size() == y.size());
    std::size_t first_diff = x.size();
    for (std::size_t k = x.size(); k-- > 0;)
      if (!same_bits(x.time_s[k], y.time_s[k]) || !same_bits(x.displacement_m[k], y.displacement_m[k]) ||
          !same_bits(x.force_N[k], y.force_N[k]))
        first_diff = k;
    INFO("record " << x.id << " sample " << first_diff);
    CHECK(first_diff == x.size());
  }
}

Dataset small_synthetic(int n) {
  SynthOptions o;
  o.count = n;
  o.seed = 77;
  return synthesize_dataset(o).dataset;
}

}  // namespace

TEST_CASE("Folder and HDF5 bundle round trips are lossless", "[labdata]") {
  TempDir tmp("roundtrip");
  Dataset ds = small_synthetic(12);
  ds.records[3].notes = "quoted, \"notes\"\twith tab";
  ds.records[4].mass_kg = kNaN;  // not weighed
  fs::create_directories(tmp.path / "a");
  write_dataset_folder(ds, tmp.path / "a");
  const Dataset a = read_dataset_folder(tmp.path / "a");
  require_same(ds, a);  // the generator makes values that print and parse back exactly
  write_hdf5_bundle(a, tmp.path / "b.h5");
  const Dataset b = read_hdf5_bundle(tmp.path / "b.h5");
  require_same(a, b);
  fs::create_directories(tmp.path / "c");
  write_dataset_folder(b, tmp.path / "c");
  for (const auto& e : fs::recursive_directory_iterator(tmp.path / "a")) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), tmp.path / "a");
    INFO(rel.string());
    CHECK(read_text(e.path()) == read_text(tmp.path / "c" / rel));
  }
  // Arbitrary doubles (not from text) survive the bundle bit for bit.
  Dataset odd = ds;
  odd.records[0].force_N[5] = 1.0 / 3.0;
  odd.records[0].displacement_m[6] = std::nextafter(1e-3, 1.0);
  write_hdf5_bundle(odd, tmp.path / "odd.h5");
  require_same(odd, read_hdf5_bundle(tmp.path / "odd.h5"));
}

TEST_CASE("Long CSV and raw tab-separated logs with a decimal comma", "[labdata]") {
  TempDir tmp("import");
  write_text(tmp.path / "long.csv",
             "id,mass_g,height_mm,time_s,displacement_mm,force_N\n"
             "r1,30.5,25,0,0,0\nr1,30.5,25,0.02,0.01,100\nr2,12,18,0,0,1\nr1,30.5,25,0.04,0.02,200\nr2,12,18,0.02,0.05,60\n");
  const Dataset l = read_long_csv(tmp.str("long.csv"), DatasetInfo{});
  REQUIRE(l.records.size() == 2);
  CHECK(l.records[0].id == "r1");
  CHECK(l.records[0].size() == 3);
  CHECK(l.records[0].mass_kg == Approx(0.0305));
  CHECK(l.records[0].force_N[2] == 200.0);
  CHECK(l.records[1].displacement_m[1] == Approx(0.05e-3));
  CHECK(l.sources[0].sample_lines[2] == 5);
  // `data check` reads a long CSV directly; r2 (first row on line 4) has too few samples.
  const auto chk = run_cli("data check " + tmp.str("long.csv"));
  CHECK(chk.status == 1);
  CHECK(chk.output.find("long.csv:4: error: record r2: samples: expected a force curve, found 2 samples") != std::string::npos);

  // A LabVIEW-like log: preamble, Swedish headers, decimal comma, force in kN.
  write_text(tmp.path / "logs" / "sten07.txt",
             "Provning 2012-05-03\nRigg: hydraulpress\nTid\tFörflyttning\tKraft\n0,00\t0,000\t0,001\n0,02\t0,013\t0,0525\n0,04\t0,030\t1,25\n");
  RawLogOptions ro = raw_log_options_with_mapping({}, "time_s=Tid,displacement_mm=Förflyttning,force_kN=Kraft");
  ro.skip_lines = 2;
  const Dataset r = read_raw_logs({tmp.str("logs/sten07.txt")}, ro, DatasetInfo{}, "");
  REQUIRE(r.records.size() == 1);
  CHECK(r.records[0].id == "sten07");
  CHECK(r.records[0].force_N[2] == Approx(1250.0));
  CHECK(r.records[0].displacement_m[1] == Approx(0.013e-3));
  CHECK(r.records[0].time_s[1] == Approx(0.02));
  // The same mapping from a dataset.toml [import] table.
  write_text(tmp.path / "dataset.toml",
             "name = \"raw\"\n[import]\ndelimiter = \"tab\"\nskip_lines = 2\ndecimal_comma = true\n"
             "[import.columns]\ntime_s = \"Tid\"\ndisplacement_mm = \"Förflyttning\"\nforce_kN = \"Kraft\"\n");
  const Dataset r2 = read_raw_logs({tmp.str("logs/sten07.txt")}, raw_log_options_from_toml(tmp.str("dataset.toml")), DatasetInfo{}, "");
  CHECK(r2.records[0].force_N == r.records[0].force_N);
}

TEST_CASE("CLI import: raw logs to a folder, folder to a bundle and back", "[labdata]") {
  TempDir tmp("cli_import");
  write_text(tmp.path / "in" / "dataset.toml",
             "name = \"lab\"\n[rock]\ndensity_kg_m3 = 2630\n[import]\nskip_lines = 0\n[import.columns]\ntime_s = \"Tid\"\n"
             "displacement_mm = \"Pos\"\nforce_N = \"Kraft\"\n");
  std::string log = "Tid\tPos\tKraft\n";
  for (int i = 0; i <= 60; ++i) {
    const double d = 0.02 * i, f = i <= 50 ? 160.0 * i : 300.0;
    log += std::to_string(i * 2 / 100) + "," + (i * 2 % 100 < 10 ? "0" : "") + std::to_string(i * 2 % 100) + "\t" +
           std::to_string(d) + "\t" + std::to_string(f) + "\n";
  }
  write_text(tmp.path / "in" / "t1.tsv", log);
  write_text(tmp.path / "in" / "index.csv", "id,mass_g,height_mm\nt1,40,25\n");
  const auto a = run_cli("data import " + tmp.str("in/t1.tsv") + " --info " + tmp.str("in/dataset.toml") + " --index " +
                         tmp.str("in/index.csv") + " --out " + tmp.str("lab"));
  INFO(a.output);
  REQUIRE(a.status == 0);
  const Dataset lab = read_dataset_folder(tmp.path / "lab");
  REQUIRE(lab.records.size() == 1);
  CHECK(lab.records[0].time_s[51] == Approx(1.02));
  const auto b = run_cli("data import " + tmp.str("lab") + " --out " + tmp.str("lab.h5"));
  REQUIRE(b.status == 0);
  const auto c = run_cli("data import " + tmp.str("lab.h5") + " --out " + tmp.str("lab2"));
  REQUIRE(c.status == 0);
  CHECK(read_text(tmp.path / "lab" / "index.csv") == read_text(tmp.path / "lab2" / "index.csv"));
  CHECK(read_text(tmp.path / "lab" / "records" / "t1.csv") == read_text(tmp.path / "lab2" / "records" / "t1.csv"));
  const auto s = run_cli("data stats " + tmp.str("lab.h5"));
  CHECK(s.status == 0);
  CHECK(s.output.find("mean strength") != std::string::npos);
  // An existing output is not replaced without --force.
  const auto again = run_cli("data import " + tmp.str("lab") + " --out " + tmp.str("lab2"));
  CHECK(again.status == 2);
  CHECK(again.output.find("exists already") != std::string::npos);
}
