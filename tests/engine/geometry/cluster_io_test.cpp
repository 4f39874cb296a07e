// Cluster files: thesis format, plain x y z r, HDF5 with bonds; round trips and error messages;
// overlap validation.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "engine/geometry/cluster_bytes.hpp"
#include "engine/geometry/cluster_io.hpp"
#include "engine/geometry/format_error.hpp"
#include "engine/geometry/overlap_check.hpp"
#include "rng/rng.hpp"

using namespace bpmcal::engine;
using bpmcal::Rng;
namespace fs = std::filesystem;

namespace {
fs::path temp_file(const std::string& name) {
  return fs::temp_directory_path() / ("bpmcal_cluster_" + std::to_string(::getpid()) + "_" + name);
}
void write(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }
ClusterTemplate sample_cluster(int n) {
  Rng rng(6);
  ClusterTemplate c;
  for (int i = 0; i < n; ++i) {
    c.positions.emplace_back(rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02));
    c.radii.push_back(rng.uniform(0.6e-3, 3e-3));
  }
  return c;
}
}  // namespace

TEST_CASE("thesis cluster and xyzr files round-trip exactly", "[geometry][cluster]") {
  const auto c = sample_cluster(50);
  const fs::path t = temp_file("c.txt"), x = temp_file("c.xyzr");
  write(t, thesis_cluster_text(c, 1e-3));
  write(x, xyzr_text(c));
  // The thesis layout: the count, then 4 columns with the scale = radius / 1 mm.
  std::ifstream in(t);
  std::string first;
  std::getline(in, first);
  CHECK(first == "50");
  double a, b, cc, scale;
  in >> a >> b >> cc >> scale;
  CHECK(scale == Approx(c.radii[0] / 1e-3).epsilon(1e-15));
  const auto r1 = read_thesis_cluster(t, 1e-3);
  const auto r2 = read_xyzr(x);
  REQUIRE(r1.size() == 50);
  CHECK(r1.positions == c.positions);
  CHECK(r2.positions == c.positions);
  CHECK(r2.radii == c.radii);
  for (std::size_t i = 0; i < c.size(); ++i) CHECK(r1.radii[i] == Approx(c.radii[i]).epsilon(1e-15));
  // The shipped benchmark ball reads as 1,376 spheres.
  CHECK(read_xyzr(fs::path(BPMCAL_SOURCE_DIR) / "data/bench/spb_ball_40mm.xyzr").size() == 1376);
  fs::remove(t);
  fs::remove(x);
}

TEST_CASE("cluster readers name the file and line of bad input", "[geometry][cluster]") {
  const fs::path p = temp_file("bad.txt");
  write(p, "3\n0 0 0 1\n0 0 0.01 1\n");
  CHECK_THROWS_WITH(read_thesis_cluster(p), Catch::Contains(p.string()) && Catch::Contains("says 3 spheres but 2"));
  write(p, "2\n0 0 0 1\n0 0 x 1\n");
  CHECK_THROWS_WITH(read_thesis_cluster(p), Catch::Contains(p.string() + ":3") && Catch::Contains("expected 4 numbers"));
  write(p, "1\n0 0 0 -2\n");
  CHECK_THROWS_WITH(read_thesis_cluster(p), Catch::Contains(":2") && Catch::Contains("must be > 0"));
  write(p, "0 0 0 0.001\n0 0 0.01 -0.001\n");
  CHECK_THROWS_WITH(read_xyzr(p), Catch::Contains(p.string() + ":2") && Catch::Contains("radius"));
  write(p, "0 0 0.001\n");
  CHECK_THROWS_WITH(read_xyzr(p), Catch::Contains(":1") && Catch::Contains("x y z r"));
  CHECK_THROWS_WITH(read_cluster_h5(p), Catch::Contains("not an HDF5 file"));
  fs::remove(p);
}

TEST_CASE("HDF5 cluster carries spheres, bonds and metadata", "[geometry][cluster][hdf5]") {
  auto c = sample_cluster(30);
  c.bonds.pairs = {{0, 1}, {2, 5}, {7, 29}};
  c.bonds.values.push_back({"radius", "m", {1e-3, 2e-3, 3e-3}});
  c.bonds.values.push_back({"sigma_c", "Pa", {3.6e7, 3.6e7, 2.4e7}});
  c.metadata = {{"command", "bpmcal cluster --shape sphere:0.02"}, {"shape", "sphere"}};
  const fs::path p = temp_file("c.h5");
  write_cluster_h5(p, c);
  const auto r = read_cluster_h5(p);
  CHECK(r.positions == c.positions);
  CHECK(r.radii == c.radii);
  CHECK(r.bonds.pairs == c.bonds.pairs);
  REQUIRE(r.bonds.values.size() == 2);
  CHECK(r.bonds.values[0].name == "radius");
  CHECK(r.bonds.values[0].unit == "m");
  CHECK(r.bonds.values[1].values == c.bonds.values[1].values);
  CHECK(r.metadata == c.metadata);
  // Without bonds there is no bonds group, and it still reads.
  ClusterTemplate plain = sample_cluster(5);
  write_cluster_h5(p, plain);
  CHECK(read_cluster_h5(p).bonds.empty());
  fs::remove(p);
}

TEST_CASE("overlap validation reports the pairs beyond tolerance", "[geometry][cluster]") {
  ClusterTemplate c;
  c.positions = {{0, 0, 0}, {0.0019, 0, 0}, {0.01, 0, 0}, {0.01, 0.00199, 0}};
  c.radii = {1e-3, 1e-3, 1e-3, 1e-3};
  // Pair (0,1) overlaps by 0.1 mm = 10 % of r, pair (2,3) by 0.01 mm = 1 %.
  auto o = find_overlaps(c.positions, c.radii, 0.05);
  REQUIRE(o.size() == 1);
  CHECK(o[0].i == 0);
  CHECK(o[0].j == 1);
  CHECK(o[0].depth == Approx(1e-4).epsilon(1e-9));
  CHECK(o[0].relative == Approx(0.1).epsilon(1e-9));
  CHECK(find_overlaps(c.positions, c.radii, 0.005).size() == 2);
  CHECK(max_relative_overlap(c.positions, c.radii) == Approx(0.1).epsilon(1e-9));
}

TEST_CASE("a cluster as bytes (out of the reading child): exact both ways, cut bytes refused", "[geometry][cluster]") {
  auto c = sample_cluster(7);
  c.bonds.pairs = {{0, 1}, {3, 6}};
  c.bonds.values.push_back({"radius", "m", {1e-3, 0.1 + 0.2}});
  c.metadata = {{"command", std::string("a\0b", 3)}};
  const std::string bytes = bpmcal::engine::encode_cluster(c);
  const auto r = bpmcal::engine::decode_cluster(bytes, "c.h5");
  CHECK(r.positions == c.positions);
  CHECK(r.radii == c.radii);
  CHECK(r.bonds.pairs == c.bonds.pairs);
  REQUIRE(r.bonds.values.size() == 1);
  CHECK(r.bonds.values[0].values == c.bonds.values[0].values);  // 0.1 + 0.2 to the bit
  CHECK(r.metadata == c.metadata);
  for (const std::size_t keep : {std::size_t{0}, std::size_t{5}, bytes.size() / 2, bytes.size() - 1})
    CHECK_THROWS_WITH(bpmcal::engine::decode_cluster(bytes.substr(0, keep), "c.h5"),
                      "c.h5: the cluster reader's answer is cut short");
}

TEST_CASE("the envelope volume `bpmcal cluster` states is read from xyzr and HDF5 files, and checked",
          "[geometry][cluster]") {
  CHECK(envelope_volume_in("spheres 196, envelope volume 1.41372e-05 m^3, packing fraction 0.662091") == 1.41372e-05);
  CHECK(std::isnan(envelope_volume_in("spheres 196, packing fraction 0.66")));
  CHECK(std::isnan(envelope_volume_in("envelope volume 2 mm^3")));
  // Two spheres of 1 mm in a stated 1e-8 m^3 envelope: packing fraction 2 x 4.19e-9 / 1e-8 = 0.84.
  const fs::path p = temp_file("env.xyzr");
  const std::string head = "# bpmcal cluster --shape box\n# spheres 2, envelope volume 1e-08 m^3, packing fraction 0.84\n";
  write(p, head + "0 0 0 0.001\n0 0 0.002 0.001\n");
  const ClusterTemplate c = read_xyzr(p);
  CHECK(c.envelope_volume == 1e-8);
  CHECK(c.solid_volume() / c.envelope_volume == Approx(2.0 * 4.0 / 3.0 * 3.14159265358979 * 1e-9 / 1e-8));
  // A plain file states none.
  write(p, "0 0 0 0.001\n");
  CHECK(std::isnan(read_xyzr(p).envelope_volume));
  // An envelope smaller than the spheres (a packing fraction above 1) or not a number is refused
  // with the file and the comment's line.
  write(p, "# x\n# spheres 2, envelope volume 1e-09 m^3\n0 0 0 0.001\n0 0 0.002 0.001\n");
  CHECK_THROWS_WITH(read_xyzr(p), Catch::Contains(p.string() + ":2") && Catch::Contains("at least the spheres' own"));
  write(p, "# spheres 2, envelope volume nan m^3\n0 0 0 0.001\n");
  CHECK_THROWS_WITH(read_xyzr(p), Catch::Contains(p.string() + ":1") && Catch::Contains("envelope volume"));
  write(p, "# spheres 2, envelope volume lots\n0 0 0 0.001\n");
  CHECK_THROWS_WITH(read_xyzr(p), Catch::Contains(p.string() + ":1") && Catch::Contains("expected a number of m^3"));
  fs::remove(p);
  // HDF5: the metadata "result" carries it.
  ClusterTemplate h = sample_cluster(3);
  h.metadata = {{"result", "spheres 3, envelope volume 0.001 m^3, packing fraction 0.1"}};
  const fs::path q = temp_file("env.h5");
  write_cluster_h5(q, h);
  CHECK(read_cluster_h5(q).envelope_volume == 0.001);
  fs::remove(q);
}
