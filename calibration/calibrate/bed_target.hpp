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

#include "calibration/labdata/bed_dataset.hpp"
#include "calibration/protocols/bed_protocol.hpp"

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
// sieved: read BedEnergyPoint::t10_sieved_percent (as a lab measures t10) instead of the
// fragments' exact t10.
double t10_at_energy(const std::vector<BedEnergyPoint>& curve, double e, bool* reached = nullptr, bool sieved = false);

// Runs the setup with material `m` (setup and material must be validated).
BedTargetResult run_bed_target(const SpbMaterial& m, const BedTargetSetup& setup, double energy_J_kg);

}  // namespace bpmcal::calib

namespace bpmcal::calib {

// What the calibration compares a simulated bed with: one lab record reduced to its targets.
//   force curve    the lab piston force at fixed bed strains (linear interpolation of the
//                  record's curve, strain = displacement / bed height);
//   product curve  the lab product's percent passing at its own sieves (the pan left out);
//   t10            the lab t10 (%) at `energy_J_kg`, the record's own specific energy (a lab bed
//                  gives one product, so one point of the t10-energy curve).
struct BedMeasured {
  std::string record;
  std::vector<double> strains;          // (-), ascending
  std::vector<double> force_N;          // lab force at `strains` (N), each > 0
  std::vector<double> sieve_m;          // lab product sieves, descending, pan left out (m)
  std::vector<double> passing_percent;  // lab percent passing at `sieve_m`
  double energy_J_kg = kNaN;            // where t10 is compared (J/kg)
  double t10_percent = kNaN;            // lab t10 (%), at the record's t10 reference
  double t10_reference_m = kNaN;        // (m); the simulation measures t10 at the same size
  double max_strain = kNaN;             // of the lab curve (-)
};

// The lab record reduced to targets. `strains` empty: 8 strains evenly spread up to 95 % of the
// lab curve's largest strain, keeping those where the lab force is at least 5 % of its maximum (the
// loose start of a poured bed carries almost no force, and a relative residual needs a force).
// `energy_J_kg` NaN: the record's specific energy. Returns an empty string, else what is missing
// ("bed_height: not known ..."), for the spec reader to put after file:line:key.
std::string measure_bed_record(const BedRecord& r, const BedRecordSummary& s, const std::vector<double>& strains,
                               double energy_J_kg, BedMeasured& out);

// A simulated bed against the lab targets:
//   force_distance   = sqrt(mean_k ((F_sim(e_k) - F_lab(e_k)) / F_lab(e_k))^2), RMS relative
//                      force error at the fixed strains (NaN when the run ends before the largest);
//   product_distance = sqrt(mean_k ((P_sim(d_k) - P_lab(d_k)) / 100)^2), RMS of the passing
//                      fraction at the lab sieves (P_sim by SieveAnalysis::passing_at);
//   t10_percent      = simulated t10 at the lab energy (t10_at_energy of the sieved t10, the
//                      lab's way of reading it; below that energy the run's last).
struct BedComparison {
  bool ok = false;
  double force_distance = kNaN;
  double product_distance = kNaN;
  double t10_percent = kNaN;
  bool energy_reached = false;
  double specific_energy_J_kg = kNaN;   // final, simulated
  double t10_final = kNaN;
  double broken_bonds = 0, bonds = 0, spheres = 0, steps = 0;
  std::vector<double> force_N;          // simulated, at the measured strains (NaN beyond the run)
  std::vector<double> passing_percent;  // simulated, at the measured sieves
};
BedComparison compare_bed(const BedMeasured& m, const BedTargetResult& sim);

// y(x) by linear interpolation of ascending x; NaN outside [x.front(), x.back()].
double interpolate_curve(const std::vector<double>& x, const std::vector<double>& y, double at);

}  // namespace bpmcal::calib
