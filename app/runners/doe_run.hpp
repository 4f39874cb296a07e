#pragma once
// The work behind `bpmcal doe design` and `bpmcal doe analyze`, callable without the command
// line parser (app/doe_command.cpp binds the options).
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace bpmcal::calib {

struct DoeDesignOptions {
  std::string factors_file;          // TOML, see factor_file.hpp
  std::string type = "full";         // full | fractional | pb | ccd | bbd | lhs
  int resolution = 0;                // fractional: minimum resolution (0: not set)
  int runs = 0;                      // fractional, pb: number of runs; lhs: required; ccd: factorial part
  std::string generators;            // fractional: e.g. "E=ABC F=BCD"
  int center = -1;                   // centre points (per block); -1: 4 for ccd, 3 for bbd, 0 else
  int replicates = 1;
  int blocks = 1;                    // full / fractional: 2, 4 or 8
  std::string foldover;              // full / fractional: "full" or a factor letter or name
  std::string ccd = "circumscribed"; // circumscribed | inscribed | face
  std::string alpha = "rotatable";   // rotatable | orthogonal
  std::uint64_t seed = 1;
  bool randomize = true;
  int lhs_iterations = -1;
  std::string output;                // design CSV (required)
  std::string json;                  // optional design summary JSON
  bool force = false;                // replace an existing output / json file
  std::string command_line;          // echoed into the CSV
};

int run_doe_design(const DoeDesignOptions& o, std::ostream& out);

struct DoeAnalyzeOptions {
  std::string design_file;
  std::vector<std::string> responses;
  bool json = false;                 // print JSON instead of tables
  std::string output;                // also write the JSON here
  std::string model = "auto";        // auto | linear | interactions | quadratic | full
  int max_order = 0;
  double alpha = 0.05;
  std::vector<std::string> desirability;  // "NAME:max:L:T[:s]" | "NAME:min:T:U[:s]" | "NAME:target:L:T:U[:s[:t]]"
  std::uint64_t seed = 1;
};

int run_doe_analyze(const DoeAnalyzeOptions& o, std::ostream& out);

}  // namespace bpmcal::calib
