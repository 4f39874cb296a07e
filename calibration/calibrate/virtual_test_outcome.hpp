#pragma once
// What one virtual SPB test contributes to a calibration: the quantities the lab-data code
// measures on its record (same detection, same Hiramatsu-Oka strength as for the lab's rocks),
// plus diagnostics. Plain doubles so that an outcome travels between MPI ranks and into the
// campaign store bit-exactly (to_array / from_array). The array's layout is the campaign store's
// outcome schema: a field added here grows kFields, and the store refuses (on --resume) a store
// written with another kFields rather than misreading its positions (campaign_store.cpp).
#include <array>
#include <cstddef>
#include <string>

#include "calibration/labdata/breakage_detection.hpp"
#include "calibration/labdata/curve_features.hpp"
#include "calibration/protocols/spb_protocol.hpp"

namespace bpmcal::calib {

struct TestOutcome {
  bool valid = false;              // contact reached and the simulation stayed stable
  bool broken = false;             // detection found a main breakage
  double height_m = kNaN;          // plate gap at the contact threshold (m)
  double mass_kg = kNaN;           // rock mass at the unscaled density, of the envelope where known (kg, SpbResult)
  double critical_force_N = kNaN;  // broken: main breakage; unbroken: highest force (N)
  double strength_Pa = kNaN;       // thesis Eq. 19 (a lower bound when unbroken)
  double compression_at_break = kNaN;  // (-)
  double secant_stiffness_N_per_m = kNaN;
  double t10_percent = kNaN;
  double largest_fragment = kNaN;  // mass fraction (-)
  double broken_bonds = 0, bonds = 0, steps = 0, mass_scale = 1;
  // The record's curve features (calibration/labdata/curve_features.hpp), from the same code as
  // the lab's records; ok = false (NaN features) when unbroken or invalid.
  CurveFeatures curve;

  static constexpr std::size_t kFields = 24;
  std::array<double, kFields> to_array() const;
  static TestOutcome from_array(const std::array<double, kFields>& a);
};

// The wire format of an outcome (the campaign store's blob and MPI's messages): one double per
// field of this table, each field named. The store records the names (outcome_schema) and
// refuses a store written with other fields, so a field added, removed or moved is never read
// at the wrong place.
struct OutcomeField {
  const char* name;
  double (*get)(const TestOutcome&);
  void (*set)(TestOutcome&, double);
};
const std::array<OutcomeField, TestOutcome::kFields>& outcome_fields();
// The field names joined by ','.
std::string outcome_schema();

// Detection on the test's record with the options the measured data set is analysed with.
TestOutcome outcome_of(const SpbResult& r, const DetectionOptions& detection);

}  // namespace bpmcal::calib
