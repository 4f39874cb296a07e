// `bpmcal sim`: the shipped example runs and its output is physical; bad scenes give one-line
// file:line:key errors, a non-zero exit, and no output folder.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "tests/cli_run.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using Run = bpmcal::test_support::CliRun;

Run run_sim(const std::string& args) { return bpmcal::test_support::run_cli("sim " + args); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("bpmcal_scene_test_" + std::to_string(::getpid())) / name;
  fs::create_directories(d.parent_path());
  fs::remove_all(d);
  return d;
}

std::vector<std::vector<double>> csv_rows(const std::string& text, std::vector<std::string>& header) {
  std::stringstream s(text);
  std::string line;
  std::getline(s, line);
  std::stringstream h(line);
  std::string cell;
  while (std::getline(h, cell, ',')) header.push_back(cell);
  std::vector<std::vector<double>> rows;
  while (std::getline(s, line)) {
    std::stringstream r(line);
    std::vector<double> row;
    while (std::getline(r, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

// A minimal valid scene with one line replaced or appended, written to a temp file.
fs::path scene_with(const std::string& name, const std::string& extra, const std::string& sim_extra = "") {
  const fs::path p = scratch(name + ".toml");
  std::ofstream o(p);
  o << "[simulation]\nduration = 0.001\n" << sim_extra
    << "\n[[particles]]\nspheres = [[0.0, 0.0, 0.01, 0.001]]\n\n"
       "[[wall]]\ntype = \"plane\"\nname = \"floor\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n"
    << extra;
  return p;
}

}  // namespace

TEST_CASE("bpmcal sim runs the shipped example scene and writes a physical series", "[sim]") {
  const fs::path out = scratch("example");
  const Run r = run_sim(std::string(BPMCAL_SOURCE_DIR) + "/data/scenes/example_pour.toml --quiet --out " + out.string());
  INFO(r.output);
  REQUIRE(r.status == 0);
  for (const char* f : {"series.csv", "summary.json", "snapshots.h5", "snapshots.xmf", "scene.toml"})
    CHECK(fs::exists(out / f));
  std::vector<std::string> header;
  const auto rows = csv_rows(slurp(out / "series.csv"), header);
  REQUIRE(header.size() > 11);
  CHECK(header[0] == "time_s");
  CHECK(header[9] == "total_energy_J");
  CHECK(std::find(header.begin(), header.end(), "plate_force_z_N") != header.end());
  CHECK(std::find(header.begin(), header.end(), "plate_displacement_z_m") != header.end());
  // 0.06 s at one row per ms, plus the start.
  CHECK(rows.size() >= 60);
  CHECK(rows.size() <= 62);
  CHECK(rows.back()[0] == Approx(0.06).epsilon(1e-3));
  // The plate follows its velocity programme: at rest to 0.03 s, ramp to 0.5 m/s by 0.04 s,
  // then constant: displacement -(0.5 * 0.01 / 2 + 0.5 * 0.02) = -0.0125 m at 0.06 s.
  const auto dz = std::find(header.begin(), header.end(), "plate_displacement_z_m") - header.begin();
  CHECK(rows.back()[static_cast<std::size_t>(dz)] == Approx(-0.0125).epsilon(1e-3));
  // Energy account closes: total (incl. losses and wall work) stays within 1 % of the start.
  CHECK(rows.back()[9] == Approx(rows.front()[9]).epsilon(0.01));
  // Gravity did work: potential energy fell.
  CHECK(rows.back()[4] < rows.front()[4]);
  const std::string xmf = slurp(out / "snapshots.xmf");
  CHECK(xmf.find("snapshots.h5:/snapshot_000000/position_m") != std::string::npos);
  CHECK(xmf.find("CollectionType=\"Temporal\"") != std::string::npos);
  CHECK(slurp(out / "summary.json").find("\"status\": \"completed\"") != std::string::npos);
}

TEST_CASE("bpmcal sim is deterministic: two runs give identical series", "[sim][determinism]") {
  const fs::path a = scratch("det_a"), b = scratch("det_b");
  const std::string scene = std::string(BPMCAL_SOURCE_DIR) + "/data/scenes/example_pour.toml --quiet";
  REQUIRE(run_sim(scene + " --out " + a.string()).status == 0);
  REQUIRE(run_sim(scene + " --threads 2 --out " + b.string()).status == 0);
  CHECK(slurp(a / "series.csv") == slurp(b / "series.csv"));
}

TEST_CASE("bad scenes: one-line file:line:key errors, exit 2, nothing written", "[sim][errors]") {
  struct Case {
    const char* name;
    std::string extra, sim_extra;
    const char* expect;  // in the message, after "FILE:LINE: "
  };
  const std::vector<Case> cases = {
      {"unknown_key", "", "durration = 1.0\n", ":3: simulation.durration: unknown key"},
      {"wrong_type", "", "gravity = \"down\"\n", ":3: simulation.gravity: expected an array of 3 numbers"},
      {"negative_radius", "\n[[particles]]\nspheres = [[0.0, 0.0, 0.02, -0.001]]\n", "",
       "particles[1].spheres: expected a positive radius"},
      {"overlapping_walls", "\n[[wall]]\ntype = \"plane\"\npoint = [1.0, 2.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n", "",
       ":13: wall[1]: overlaps wall 'floor' (the same plane)"},
      {"unstable_step", "", "time_step = 1e-3\n", ":3: simulation.time_step: time step 0.001 s is above the critical step"},
      {"unknown_material", "material = \"granite\"\n", "", "wall[0].material: unknown material 'granite'"},
      {"inside_wall", "\n[[particles]]\nspheres = [[0.0, 0.0, 0.0002, 0.001]]\n", "", "starts inside wall 'floor'"},
      // the contact-law options of [[interaction]] (engine/material.hpp)
      {"no_tension_type", "\n[[interaction]]\nmaterials = [\"rock\", \"steel\"]\nno_tension = 1\n", "",
       ":15: interaction[0].no_tension: expected true or false"},
      {"lever_arm_value", "\n[[interaction]]\nmaterials = [\"rock\", \"steel\"]\nlever_arm = \"centre\"\n", "",
       ":15: interaction[0].lever_arm: expected \"contact_point\" or \"radius\""},
      {"clamped_damping_value", "\n[[interaction]]\nmaterials = [\"rock\", \"steel\"]\nclamped_damping = \"thornton\"\n",
       "", ":15: interaction[0].clamped_damping: expected \"eq7\" or \"restitution\""},
      {"clamped_damping_alone", "\n[[interaction]]\nmaterials = [\"rock\", \"steel\"]\nclamped_damping = \"restitution\"\n",
       "", ":15: interaction[0].clamped_damping: clamped_damping = \"restitution\": needs no_tension = true"},
      {"clamped_restitution_floor",
       "\n[[interaction]]\nmaterials = [\"rock\", \"steel\"]\nno_tension = true\nclamped_damping = \"restitution\"\n"
       "restitution = 0.001\n",
       "", ":17: interaction[0].restitution: restitution = 0.001: expected >= 0.01"},
      {"restitution_range", "\n[[interaction]]\nmaterials = [\"rock\", \"steel\"]\nrestitution = -0.1\n", "",
       ":15: interaction[0].restitution: expected a number >= 0"},
  };
  for (const Case& c : cases) {
    const fs::path scene = scene_with(c.name, c.extra, c.sim_extra);
    const fs::path out = scratch(std::string(c.name) + "_out");
    const Run r = run_sim(scene.string() + " --quiet --out " + out.string());
    INFO(c.name << ": " << r.output);
    CHECK(r.status == 2);
    CHECK(r.output.find(scene.string() + ":") != std::string::npos);
    CHECK(r.output.find(c.expect) != std::string::npos);
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(out));
  }
}

// Two bonded rocks of a library material thrown at a plate: bonds break only at the impact,
// the intact count never rises, and the summary's bond tally adds up to the series.
TEST_CASE("bpmcal sim runs the shipped rocks example: library rocks break on impact", "[sim][rocks]") {
  const fs::path out = scratch("rocks");
  const Run r = run_sim(std::string(BPMCAL_SOURCE_DIR) + "/data/scenes/example_rocks.toml --quiet --out " + out.string());
  INFO(r.output);
  REQUIRE(r.status == 0);
  std::vector<std::string> h;
  const auto rows = csv_rows(slurp(out / "series.csv"), h);
  const auto col = [&](const std::string& name) {
    const auto it = std::find(h.begin(), h.end(), name);
    REQUIRE(it != h.end());
    return static_cast<std::size_t>(it - h.begin());
  };
  const std::size_t intact = col("intact_bonds"), fz = col("plate_force_z_N");
  REQUIRE(rows.size() > 10);
  double first_hit = -1.0;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    CHECK(rows[k][intact] <= rows[k - 1][intact]);
    if (first_hit < 0 && rows[k][fz] != 0.0) first_hit = rows[k][0];
    if (rows[k][intact] < rows[0][intact]) CHECK(first_hit >= 0.0);  // no bond breaks in free flight
  }
  const double broken = rows[0][intact] - rows.back()[intact];
  CHECK(broken > 0);
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  CHECK(summary["rocks"]["bonds_formed"].get<double>() == rows[0][intact]);
  CHECK(summary["rocks"]["bonds_broken"].get<double>() == broken);
  CHECK(summary["rocks"]["material"] == "table6-example");
}

TEST_CASE("scene [[interaction]] contact-law options reach the run and are echoed in summary.json", "[sim]") {
  // restitution 0 is accepted (Eq. 7's limit, critical damping); the options are echoed.
  const fs::path scene = scene_with(
      "interaction_options",
      "\n[[interaction]]\nmaterials = [\"rock\", \"steel\"]\nrestitution = 0.0\nno_tension = true\n"
      "lever_arm = \"radius\"\n\n[[interaction]]\nmaterials = [\"rock\", \"rock\"]\nno_tension = true\n"
      "clamped_damping = \"restitution\"\nrestitution = 0.5\n");
  const fs::path out = scratch("interaction_options_out");
  const Run r = run_sim(scene.string() + " --quiet --out " + out.string());
  INFO(r.output);
  REQUIRE(r.status == 0);
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  auto interaction = [&](const char* a, const char* b) {
    for (const auto& i : summary["interactions"])
      if (i["materials"] == nlohmann::json::array({a, b})) return i;
    FAIL("no interaction " << a << "-" << b << " in summary.json");
    return nlohmann::json();
  };
  const auto rs = interaction("rock", "steel");
  CHECK(rs["friction"] == 0.7);
  CHECK(rs["restitution"] == 0.0);
  CHECK(rs["rolling_friction"] == 0.001);
  CHECK(rs["no_tension"] == true);
  CHECK(rs["clamped_damping"] == "eq7");
  CHECK(rs["lever_arm"] == "radius");
  const auto rr = interaction("rock", "rock");
  CHECK(rr["friction"] == 0.5);
  CHECK(rr["restitution"] == 0.5);
  CHECK(rr["no_tension"] == true);
  CHECK(rr["clamped_damping"] == "restitution");
  CHECK(rr["lever_arm"] == "contact_point");
}
