// An existing output is never lost by accident: `sim --out` and `doe design -o` refuse it without
// --force (exit 2, the message names the option and the path, the old content untouched), and
// with --force the old output is replaced only by a complete new one.
#include <catch2/catch.hpp>

#include "tests/cli_run.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace {

using bpmcal::test_support::run_cli;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("bpmcal_existing_output_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// One sphere on a floor for 1 ms: a complete run in well under a second.
fs::path tiny_scene(const fs::path& dir) {
  const fs::path p = dir / "tiny.toml";
  write(p, "[simulation]\nduration = 0.001\n\n[[particles]]\nspheres = [[0.0, 0.0, 0.01, 0.001]]\n\n"
           "[[wall]]\ntype = \"plane\"\nname = \"floor\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n");
  return p;
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> n;
  for (const auto& e : fs::directory_iterator(dir)) n.push_back(e.path().filename().string());
  std::sort(n.begin(), n.end());
  return n;
}

}  // namespace

TEST_CASE("sim refuses an existing --out folder or file without --force and leaves it as it was", "[sim]") {
  const fs::path dir = scratch("sim_refuse");
  const fs::path scene = tiny_scene(dir);
  const fs::path folder = dir / "out";
  fs::create_directories(folder);
  write(folder / "notes.txt", "precious\n");
  const fs::path file = dir / "out.txt";
  write(file, "also precious\n");

  struct Case {
    std::string args;
    fs::path target;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"--out " + folder.string(), folder, "exists already (pass --force to replace it)"},
      {"--out " + file.string(), file, "exists and is not a folder"},
      {"--out " + file.string() + " --force", file, "exists and is not a folder"},
  };
  for (const Case& c : cases) {
    const auto r = run_cli("sim " + scene.string() + " --quiet " + c.args);
    INFO(c.args << "\n" << r.output);
    CHECK(r.status == 2);
    CHECK(r.output.find("bpmcal: error: " + c.target.string() + ": --out: " + c.says) != std::string::npos);
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
  }
  CHECK(names_in(folder) == std::vector<std::string>{"notes.txt"});
  CHECK(slurp(folder / "notes.txt") == "precious\n");
  CHECK(fs::is_regular_file(file));
  CHECK(slurp(file) == "also precious\n");
  // Nothing staged was left beside the outputs.
  CHECK(names_in(dir) == std::vector<std::string>{"out", "out.txt", "tiny.toml"});
  fs::remove_all(dir);
}

TEST_CASE("sim --force replaces an existing --out folder with the complete new output", "[sim]") {
  const fs::path dir = scratch("sim_force");
  const fs::path scene = tiny_scene(dir);
  const fs::path folder = dir / "out";
  fs::create_directories(folder);
  write(folder / "notes.txt", "old\n");
  const auto r = run_cli("sim " + scene.string() + " --quiet --force --out " + folder.string());
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK(!fs::exists(folder / "notes.txt"));
  for (const char* f : {"series.csv", "summary.json", "snapshots.h5", "snapshots.xmf", "scene.toml"})
    CHECK(fs::exists(folder / f));
  CHECK(names_in(dir) == std::vector<std::string>{"out", "tiny.toml"});

  // A run that fails (a bad scene) with --force keeps the previous output.
  const fs::path bad = dir / "bad.toml";
  write(bad, "[simulation]\nduration = -1\n");
  const auto b = run_cli("sim " + bad.string() + " --quiet --force --out " + folder.string());
  INFO(b.output);
  CHECK(b.status != 0);
  CHECK(fs::exists(folder / "summary.json"));
  CHECK(names_in(dir) == std::vector<std::string>{"bad.toml", "out", "tiny.toml"});
  fs::remove_all(dir);
}

TEST_CASE("doe design refuses an existing -o or --json file without --force", "[doe]") {
  const fs::path dir = scratch("doe");
  const std::string factors = std::string(BPMCAL_SOURCE_DIR) + "/doe/examples/two_factors.toml";
  const fs::path csv = dir / "d.csv";
  const fs::path json = dir / "d.json";
  write(csv, "precious\n");
  const std::string base = "doe design --factors " + factors + " --type full ";

  auto r = run_cli(base + "-o " + csv.string());
  INFO(r.output);
  CHECK(r.status == 2);
  CHECK(r.output.find("bpmcal: error: " + csv.string() + ": -o: exists already (pass --force to replace it)") != std::string::npos);
  CHECK(slurp(csv) == "precious\n");

  fs::remove(csv);
  write(json, "{}\n");
  r = run_cli(base + "-o " + csv.string() + " --json " + json.string());
  INFO(r.output);
  CHECK(r.status == 2);
  CHECK(r.output.find(json.string() + ": --json: exists already") != std::string::npos);
  CHECK(!fs::exists(csv));
  CHECK(slurp(json) == "{}\n");

  r = run_cli(base + "-o " + csv.string() + " --json " + json.string() + " --force");
  INFO(r.output);
  CHECK(r.status == 0);
  CHECK(slurp(csv).find("std_order") != std::string::npos);
  CHECK(slurp(json) != "{}\n");
  fs::remove_all(dir);
}
