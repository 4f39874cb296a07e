// Lab bed data: write -> read round trip (byte-identical), syntax errors with file:line:key,
// content checks with their places.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "calibration/labdata/bed_dataset.hpp"
#include "calibration/util/input_error.hpp"
#include "calibration/util/csv_table.hpp"

using namespace bpmcal;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("bpmcal_bed_data_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void put(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

calib::BedDataset sample_dataset() {
  calib::BedDataset ds;
  ds.info.name = "kallered-bed";
  ds.info.description = "piston-and-die tests, \"quoted\" text";
  ds.info.provenance = "hand-made for a test";
  ds.info.synthetic = true;
  ds.info.rock_description = "amphibolite";
  ds.info.density_kg_m3 = 2630.0;
  ds.info.die_diameter_m = 0.15;
  calib::BedRecord r;
  r.id = "B1";
  r.mass_kg = 2.5;
  r.bed_height_m = 0.1;
  r.t10_reference_m = 0.0266;
  for (int k = 0; k <= 20; ++k) {
    r.time_s.push_back(0.5 * k);
    r.displacement_m.push_back(1e-3 * k);
    r.force_N.push_back(1000.0 * k * k);
  }
  r.has_product = true;
  r.product.sieve_m = {31.5e-3, 22.4e-3, 16e-3, 8e-3, 4e-3, 2e-3};
  r.product.retained_kg = {0.0, 1.0, 0.6, 0.4, 0.2, 0.15, 0.15};
  r.has_feed = true;
  r.feed.sieve_m = {31.5e-3, 22.4e-3};
  r.feed.retained_kg = {0.0, 2.5, 0.0};
  ds.records.push_back(r);
  calib::BedRecord p;  // product only
  p.id = "B2";
  p.mass_kg = 2.0;
  p.has_product = true;
  p.product.sieve_m = {22.4e-3, 2e-3};
  p.product.retained_kg = {1.0, 0.5, 0.5};
  ds.records.push_back(p);
  return ds;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string error_of(const fs::path& dir) {
  try {
    calib::read_bed_dataset(dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("bed data: folder round trip is byte-identical and the summary is right", "[bed][data]") {
  const fs::path a = scratch("a"), b = scratch("b");
  calib::write_bed_dataset(sample_dataset(), a);
  const calib::BedDataset ds = calib::read_bed_dataset(a);
  REQUIRE(ds.records.size() == 2);
  CHECK(ds.info.description == "piston-and-die tests, \"quoted\" text");
  CHECK(ds.records[0].force_N.size() == 21);
  CHECK(ds.records[0].product.retained_kg.size() == 7);
  CHECK(ds.records[1].time_s.empty());
  calib::write_bed_dataset(ds, b);
  for (const char* f : {"bedtests.toml", "index.csv", "curves/B1.csv", "products/B1.csv", "feeds/B1.csv", "products/B2.csv"})
    CHECK(slurp(a / f) == slurp(b / f));
  const calib::BedDatasetAnalysis an = calib::analyse_bed_dataset(ds);
  CHECK(an.errors == 0);
  REQUIRE(an.records.size() == 2);
  const auto& s = an.records[0];
  // F = 1000 k^2 at x = 1 mm k: integral 1000/3 x^3 / (1e-3)^2 ... trapezoid of k^2 over 20 steps
  // = sum (k^2 + (k-1)^2)/2 = 20^3/3 + 20/6 = 2670 (x 1000 N x 1 mm).
  CHECK(s.work_J == Approx(2670.0).epsilon(1e-12));
  CHECK(s.specific_energy_J_kg == Approx(2670.0 / 2.5).epsilon(1e-12));
  CHECK(s.max_force_N == Approx(400000.0));
  CHECK(s.max_pressure_Pa == Approx(400000.0 / (0.25 * 3.14159265358979 * 0.15 * 0.15)).epsilon(1e-9));
  CHECK(s.max_strain == Approx(0.2));
  // t10 at 2.66 mm: between the 2 mm (6 %) and 4 mm (12 %) sieves, log-linear.
  const double u = std::log(2.66 / 2.0) / std::log(2.0);
  CHECK(s.t10_percent == Approx(6.0 + u * 6.0).epsilon(1e-9));
  CHECK(std::isnan(an.records[1].t10_percent));  // no reference
}

TEST_CASE("bed data: syntax errors name the file, line and column", "[bed][data]") {
  const fs::path d = scratch("syntax");
  calib::write_bed_dataset(sample_dataset(), d);
  put(d / "curves" / "B1.csv", "time_s,displacement_mm,force_N\n0,0,0\n1,0.5,abc\n");
  CHECK(error_of(d).find("curves/B1.csv:3: column 3 (force_N): expected a number, found 'abc'") != std::string::npos);
  put(d / "curves" / "B1.csv", "time_s,displacement_mm,force_N,temperature_C\n0,0,0,20\n");
  CHECK(error_of(d).find("curves/B1.csv:1: column 4 (temperature_C): unknown column") != std::string::npos);
  put(d / "curves" / "B1.csv", "time_s,displacement_mm,force_N\n0,0,0\n");
  put(d / "products" / "B1.csv", "sieve_mm,retained_g\n16,100\n8,50\n");
  CHECK(error_of(d).find("products/B1.csv:3: column 1 (sieve_mm): the last row must be the pan (sieve 0)") !=
        std::string::npos);
  put(d / "products" / "B1.csv", "sieve_mm,retained_g\n16,100\n0,50\n");
  put(d / "bedtests.toml", "name = \"x\"\n[die]\ndiameter_mm = 150\ncolour = \"red\"\n");
  CHECK(error_of(d).find("bedtests.toml:4: die.colour: unknown key") != std::string::npos);
  put(d / "bedtests.toml", "name = \"x\"\n");
  put(d / "index.csv", "id,mass_g\nB 1,2\n");
  CHECK(error_of(d).find("index.csv:2: column 1 (id): expected an id") != std::string::npos);
}

TEST_CASE("bed data: content checks list every problem with its place", "[bed][data]") {
  const fs::path d = scratch("content");
  calib::write_bed_dataset(sample_dataset(), d);
  put(d / "curves" / "B1.csv", "time_s,displacement_mm,force_N\n0,0,0\n1,1,1000\n1,2,2000\n2,1.5,3000\n3,nan,0\n");
  put(d / "products" / "B1.csv", "sieve_mm,retained_g\n16,1000\n20,500\n0,100\n");
  const calib::BedDatasetAnalysis an = calib::analyse_bed_dataset(calib::read_bed_dataset(d));
  std::string all;
  for (const auto& p : an.problems) all += p.text() + "\n";
  INFO(all);
  CHECK(all.find("curves/B1.csv:4:1: error: record B1: time: time does not increase") != std::string::npos);
  CHECK(all.find("curves/B1.csv:5:2: warning: record B1: displacement: piston moves back by 0.5 mm") != std::string::npos);
  CHECK(all.find("curves/B1.csv:6: error: record B1: sample: NaN or infinite value") != std::string::npos);
  CHECK(all.find("products/B1.csv:3:1: error: record B1: product: sieve apertures must be strictly descending") !=
        std::string::npos);
  CHECK(an.errors == 3);
  CHECK_FALSE(an.records[0].usable);
  CHECK(an.records[1].usable);
  // Mass balance: a product of 1.6 kg for a 2.5 kg bed is a warning.
  put(d / "products" / "B1.csv", "sieve_mm,retained_g\n16,1000\n8,500\n0,100\n");
  put(d / "curves" / "B1.csv", "time_s,displacement_mm,force_N\n0,0,0\n1,1,1000\n");
  const calib::BedDatasetAnalysis an2 = calib::analyse_bed_dataset(calib::read_bed_dataset(d));
  std::string all2;
  for (const auto& p : an2.problems) all2 += p.text() + "\n";
  CHECK(all2.find("products/B1.csv: warning: record B1: product: sieved mass 1600 g differs from the bed mass 2500 g") !=
        std::string::npos);
  CHECK(an2.errors == 0);
}
