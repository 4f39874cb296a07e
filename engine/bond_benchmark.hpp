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

}  // namespace bpmcal::engine
