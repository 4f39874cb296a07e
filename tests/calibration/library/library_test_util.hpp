#pragma once
// Shared pieces of the material library tests: a small, fully populated material, a scratch
// folder per process, and the CLI runner.
#include <catch2/catch.hpp>

#include "tests/cli_run.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "calibration/library/material_record.hpp"
#include "calibration/protocols/cluster_source.hpp"

namespace libtest {

namespace fs = std::filesystem;
using namespace bpmcal::calib;
namespace engine = bpmcal::engine;

inline fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("bpmcal_library_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

inline std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

using Run = bpmcal::test_support::CliRun;
using bpmcal::test_support::run_cli;

inline int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// Every field set, with values that need all 17 digits (shortest round-trip text is tested), a
// seed above 2^63, an unknown standard error (nan) and a multi-line spec.
inline CalibratedMaterial make_material(const std::string& name = "ball") {
  CalibratedMaterial m;
  m.name = name;
  m.status = "calibrated";
  m.description = "test material \"quoted\", with a comma";
  m.rock_description = "FCC ball of 1 mm spheres";
  m.material.bond.kn = 1.6701234567890123e12;
  m.material.bond.ks = 6.67e11;
  m.material.formation.sigma_c = engine::StrengthDistribution::constant_value(2.0000000000000004e6);
  m.material.formation.tau_c = engine::StrengthDistribution::weibull_dist(3.5, 2.2e6);
  m.material.formation.contact_factor = 1.01;
  m.material.rock.density = 2650.0;
  m.options.press.speed = 0.5;
  m.options.press.compression_limit = 0.1;
  m.plan.tests = 2;
  m.plan.seed = 3;
  m.plan.heights_m = {0.0072, 0.0263456789012345};
  EmbeddedTemplate t;
  t.spheres = fcc_ball(1e-3, 3.6e-3);
  t.spheres.name = "fcc-ball";
  t.source = "generated: fcc_ball(1 mm, 3.6 mm)";
  m.templates.push_back(t);
  m.size_distribution = {{1e-3, 1.0}};
  m.packing = {{"lattice", "face-centred cubic"}, {"solid fraction", "0.74 (FCC)"}};
  m.provenance.dataset_name = "kallered-synthetic";
  m.provenance.dataset_path = "data/spb/kallered-synthetic";
  m.provenance.dataset_sha256 = std::string(64, 'a');
  m.provenance.calibration_spec = "[calibrate]\nobjective = \"weibull\"\n# a comment 'quoted'\n";
  m.provenance.design_summary = "2^(3-0) full factorial, 2 centre points";
  m.provenance.objective_history = {{1, "screening", 0.5}, {2, "screening", 0.25}, {3, "refine", 0.1234567890123457}};
  m.provenance.bpmcal_version = "0.1.0";
  m.provenance.date = "2026-12-12T16:00:00Z";
  m.provenance.seeds = {{"batch", 3}, {"optimiser", 18446744073709551557ull}};
  m.parameters = {{"bond.kn", "N/m3", 1.6701234567890123e12, 4.2e10},
                  {"bond.sigma_c", "Pa", 2.0000000000000004e6, std::numeric_limits<double>::quiet_NaN()}};
  m.correlation = {{1.0, -0.375}, {-0.375, 1.0}};
  m.targets = {{"mean critical force", "N", 812.5, 799.25}, {"Weibull modulus", "-", 2.9, 3.1}};
  m.validity = {0.005, 0.03, 0.25, 0.5};
  return m;
}

}  // namespace libtest
