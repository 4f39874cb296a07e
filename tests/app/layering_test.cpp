// The folders are layers and includes point down only (README "Folders", calibration/README.md):
// every #include "..." of a source file outside tests/ names its own layer or one below it.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// Layer of a path relative to the source root, longest prefix first; rank: what may be included
// (a layer may include layers of a lower rank and its own). engine/ and doe/ are the two bottom
// layers and include neither each other nor anything else of the project.
struct Layer {
  std::string prefix;
  int rank;
};
const std::vector<Layer> kLayers = {
    {"engine/", 0},        {"doe/", 0},
    {"app/bench/", 1},     {"calibration/util/", 1},
    {"calibration/labdata/", 2}, {"calibration/design_io/", 2},
    {"calibration/protocols/", 3}, {"calibration/library/", 4},
    {"calibration/calibrate/", 5}, {"calibration/scene/", 5},
    {"reports/", 6},       {"app/runners/", 7},
    {"app/", 8},
};

const Layer* layer_of(const std::string& path) {
  const Layer* best = nullptr;
  for (const auto& l : kLayers)
    if (path.rfind(l.prefix, 0) == 0 && (!best || l.prefix.size() > best->prefix.size())) best = &l;
  return best;
}

}  // namespace

TEST_CASE("layers: every include names its own layer or one below it") {
  const fs::path root = BPMCAL_SOURCE_DIR;
  const std::regex include_re("#include \"([^\"]+)\"");
  std::vector<std::string> upward, unknown;
  int files = 0;
  for (const char* top : {"engine", "doe", "calibration", "reports", "app"}) {
    for (const auto& e : fs::recursive_directory_iterator(root / top)) {
      const std::string ext = e.path().extension().string();
      if (!e.is_regular_file() || (ext != ".cpp" && ext != ".hpp")) continue;
      const std::string rel = fs::relative(e.path(), root).generic_string();
      const Layer* from = layer_of(rel);
      REQUIRE(from);
      ++files;
      std::ifstream in(e.path());
      std::stringstream text;
      text << in.rdbuf();
      const std::string s = text.str();
      for (std::sregex_iterator m(s.begin(), s.end(), include_re), end; m != end; ++m) {
        const std::string target = (*m)[1];
        const Layer* to = layer_of(target);
        if (!to) {
          unknown.push_back(rel + " -> " + target);
          continue;
        }
        if (to == from) continue;
        const bool bottom = from->rank == 0;  // engine/ and doe/ include only themselves
        if (bottom || to->rank >= from->rank) upward.push_back(rel + " -> " + target);
      }
    }
  }
  CHECK(files > 300);
  INFO("upward: " << (upward.empty() ? std::string("-") : upward.front()));
  CHECK(upward.empty());
  INFO("outside every layer: " << (unknown.empty() ? std::string("-") : unknown.front()));
  CHECK(unknown.empty());
}

TEST_CASE("layers: no production file is named like a test") {
  const fs::path root = BPMCAL_SOURCE_DIR;
  std::vector<std::string> named;
  for (const char* top : {"engine", "doe", "calibration", "reports", "app"})
    for (const auto& e : fs::recursive_directory_iterator(root / top)) {
      const std::string stem = e.path().stem().string();
      if (e.is_regular_file() && (stem.size() > 5 && stem.substr(stem.size() - 5) == "_test")) named.push_back(e.path().string());
    }
  INFO((named.empty() ? std::string("-") : named.front()));
  CHECK(named.empty());
}
