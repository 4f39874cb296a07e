#pragma once
// The bed test as a calibration target (issue 8, "Calibration"): one call that runs the bed
// test for an SpbMaterial and returns what an objective compares with the lab: the force-strain
// (and pressure-strain) curve, the product's cumulative passing curve on the lab's sieves, and
// t10 at a given specific energy. Common random numbers: the same setup (feed seed) gives every
// material the same particles, orientations and drop positions.
//
// Error channel: a run that went unstable or never touched the bed is a normal outcome: `ok`
// is false and `message` says why (an objective treats it as infeasible, like Ceres's
// CostFunction returning false).
#include <string>
#include <vector>

#include "calibration/bed/bed_test.hpp"

namespace bpmcal::calib {

struct BedTargetSetup {
  std::vector<ClusterTemplate> templates;
  BedGeometry geometry;
  BedFeed feed;
  BedOptions options;
  std::vector<double> sieves_m;  // where the product curve is wanted (descending); empty: the test's sieves
};

struct BedTargetResult {
  bool ok = false;
  std::string message;
  std::vector<double> strain;       // (-), from the contact sample on
  std::vector<double> force_N;      // same length
  std::vector<double> pressure_Pa;  // same length
  std::vector<double> sieve_m;      // product curve: apertures (m), descending
  std::vector<double> passing_percent;
  double t10_at_energy = 0.0;       // (%) at `energy_J_kg`, linear between analysis points
  double energy_J_kg = 0.0;         // the energy asked for
  bool energy_reached = false;      // false: the test ended below that energy (t10 is the last one)
  double t10_final = 0.0;           // (%)
  double specific_energy_J_kg = 0.0;  // final
  BedResult run;                    // everything else
};

// t10 (%) at specific energy `e` (J/kg) from the analysis points, linear interpolation; below the
// first point its value, above the last point the last value (reached = false).
double t10_at_energy(const std::vector<BedEnergyPoint>& curve, double e, bool* reached = nullptr);

// Runs the setup with material `m` (setup and material must be validated).
BedTargetResult run_bed_target(const SpbMaterial& m, const BedTargetSetup& setup, double energy_J_kg);

}  // namespace bpmcal::calib
