// The shipped bed specs parse (so they cannot rot) and the benchmark bed has the size issue 8
// asks for; spec errors name file, line and key.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "calibration/protocols/bed_spec.hpp"
#include "calibration/util/input_error.hpp"

using namespace bpmcal;

namespace {
std::string error_of(const std::string& text) {
  try {
    calib::parse_bed_spec(text, std::string(BPMCAL_SOURCE_DIR) + "/data/bed/test.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("bed spec: the shipped example and benchmark parse", "[bed][spec]") {
  const std::string dir = std::string(BPMCAL_SOURCE_DIR) + "/data/bed/";
  const calib::BedSpec ex = calib::read_bed_spec(dir + "example.toml");
  CHECK(ex.feed.particles == 30);
  CHECK(ex.templates.size() == 1);
  CHECK(ex.options.piston.target == calib::BedTarget::strain);
  const calib::BedSpec b = calib::read_bed_spec(dir + "benchmark.toml");
  REQUIRE(b.feed.particles == 60);
  REQUIRE(b.templates.size() == 2);
  // Particle k is template k mod 2: 30 of each.
  const std::size_t spheres = 30 * b.templates[0].size() + 30 * b.templates[1].size();
  CHECK(spheres >= 50000);
  CHECK(spheres <= 100000);
  CHECK(b.geometry.die_diameter == Approx(0.15));
  CHECK(b.material.bond.kn == Approx(1670e9));  // from data/spb-examples/table6.toml
}

TEST_CASE("bed spec: errors name the file line and key", "[bed][spec]") {
  const std::string feed =
      "[feed]\nclusters = [\"../clusters/rock26mm.xyzr\"]\nsieves_mm = [22.4, 16]\nretained_percent = [0, 100]\n";
  CHECK(error_of(feed).empty());
  CHECK(error_of("material = \"nothing.toml\"\n" + feed).find("test.toml:1: material: no such file") != std::string::npos);
  CHECK(error_of(feed + "[piston]\ntarget_strain = 0.1\ntarget_force_kN = 5\n")
            .find("test.toml:7: piston: give one of target_strain") != std::string::npos);
  CHECK(error_of(feed + "[piston]\nspeed_m_s = \"fast\"\n").find("test.toml:6: piston.speed_m_s: expected a number") !=
        std::string::npos);
  CHECK(error_of("[feed]\nclusters = [\"../clusters/rock26mm.xyzr\"]\nsieves_mm = [16, 22.4]\nretained_percent = [0, 100]\n")
            .find("descending") != std::string::npos);
  CHECK(error_of("[feed]\nclusters = [\"../clusters/rock26mm.xyzr\"]\nsieves_mm = [22.4, 16]\nretained_percent = [10, 90]\n")
            .find("top sieve") != std::string::npos);
  CHECK(error_of("[feed]\nclusters = [\"nope.xyzr\"]\nsieves_mm = [22.4, 16]\nretained_percent = [0, 100]\n")
            .find("test.toml:2: feed.clusters: no such file") != std::string::npos);
  CHECK(error_of("[die]\ndiameter_mm = -5\n" + feed).find("test.toml:2: die.diameter_mm") != std::string::npos);
  CHECK(error_of("").find("feed: missing") != std::string::npos);
}

TEST_CASE("slow: bed coarse rock regenerates bit-identically", "[bed][spec][slow]") {
  const std::string src = BPMCAL_SOURCE_DIR;
  const std::string out = "/tmp/bpmcal_bed_coarse_" + std::to_string(::getpid());
  const std::string cmd = "cd " + src + " && bash data/bed/regenerate_coarse.sh " + BPMCAL_BINARY + " " + out + " > /dev/null 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  auto slurp = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  const std::string fresh = slurp(out + "/rock26mm_coarse.xyzr");
  CHECK(!fresh.empty());
  CHECK(fresh == slurp(src + "/data/bed/rock26mm_coarse.xyzr"));
  std::filesystem::remove_all(out);
}
