#pragma once
// Throughput of a bonded body at rest (no walls, gravity on): the work of the bonded SPB
// benchmark ball (data/bench/spb_ball_40mm.xyzr, bench README) without the plates, so that the
// cost of the bond stage can be followed on its own. A CLI command prints the result; the
// function is here so that the measurement and the physics set-up are one piece of code.
//
// Set-up: bonds between every pair within contact_factor x (R_i + R_j), bond radius = the smaller
// sphere radius, thesis Table 6 bond stiffness and strengths, step = min(0.2 x Rayleigh, the bond
// limit of bond_time_step.hpp). Timing: process CPU time (std::clock), median of `runs`.
#include "engine/spheres.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace bpmcal::engine {

struct BondBenchmarkResult {
  std::size_t spheres = 0;
  std::size_t bonds = 0;
  std::size_t broken = 0;             // after the timed steps of the first run (expected 0)
  double dt = 0.0;                    // step used (s)
  double particle_steps_per_s = 0.0;  // median over the runs, one thread (1/s)
  std::vector<std::pair<std::string, double>> stage_us;  // per stage, first run (us/step, wall)
};

BondBenchmarkResult benchmark_bonded_body(const Spheres& start, double contact_factor, int steps,
                                          int runs);

// A bed of bonded clusters squeezed by a piston (issue 8's large case): `copies` x copies x
// copies copies of `cluster` (one sphere a record, its own bonds only: a copy is bonded within
// itself, contact factor 1.01, bond radius = the smaller sphere, thesis Table 6 bonds) stacked
// on a floor in a box of four side planes, gravity on, a top plate moving down at 0.25 m/s.
// The same World is run `steps` steps once for each entry of `threads`; the wall time of each
// run and a digest of the final state (every bit of x, v, w, f, t, and of the bonds' state) are
// reported, so that identical results for every thread count can be checked.
struct BedRun {
  int threads = 1;
  double seconds = 0.0;            // wall clock (s)
  double particle_steps_per_s = 0.0;
  std::uint64_t digest = 0;        // FNV-1a over the final state's bits
  std::size_t broken = 0;          // bonds broken during the run
  std::size_t contacts = 0;        // touching contacts at the end
};
struct BedBenchmarkResult {
  std::size_t spheres = 0, bonds = 0;
  double dt = 0.0;  // (s)
  std::vector<BedRun> runs;
  std::vector<std::pair<std::string, double>> stage_us;  // per stage, first run (us/step)
};
BedBenchmarkResult benchmark_bonded_bed(const Spheres& cluster, int copies, int steps,
                                        const std::vector<int>& threads);

}  // namespace bpmcal::engine
