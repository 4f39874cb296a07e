#pragma once
// The work behind `bpmcal bed` and `bpmcal bench bed` (app/bed_command.cpp binds
// these to CLI11; tests call them without parsing, STYLE.md "a thin CLI").
#include <cstdint>
#include <ostream>
#include <string>

#include "calibration/protocols/bed_protocol.hpp"
#include "calibration/protocols/bed_result_hash.hpp"

namespace bpmcal::calib {

struct BedCommandOptions {
  std::string spec;         // SPEC.toml
  std::string out;          // output folder (appears only when complete)
  bool force = false;       // replace an existing output folder
  int threads = 0;          // 0: the spec's [simulation] threads
  long long seed = -1;      // < 0: the spec's feed seed
  bool quiet = false;
  std::string check;        // a bed data set folder to check instead of running
  bool strict = false;      // --check: warnings fail too
};

// Runs a spec (or checks a data set). Returns the exit status (0; --check: 1 when errors, or
// warnings with strict). Bad input throws InputError (exit 2, nothing written); a run that goes
// unstable or never touches the bed throws std::runtime_error (exit 1, nothing written).
int run_bed_command(const BedCommandOptions& o, std::ostream& out);

struct BedBenchOptions {
  std::string spec = "data/bed/benchmark.toml";
  std::string threads = "1,2";  // comma-separated thread counts
  int repeat = 1;               // runs per thread count (the median is printed)
  double strain = 0.0;          // > 0: override the target (a target strain)
  long long particles = 0;      // > 0: override the particle count
  double settle_max_time = 0.0; // > 0: override [settle] max_time_s (s), for short scaling runs
};

// Prints wall time, CPU time, particle-steps/s/core per thread count and whether the results
// of every thread count are bit-identical (a hash of the curve, the t10 curve and the product).
int run_bed_bench(const BedBenchOptions& o, std::ostream& out);

}  // namespace bpmcal::calib
