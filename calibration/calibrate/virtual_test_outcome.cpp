#include "calibration/calibrate/virtual_test_outcome.hpp"

#include "calibration/labdata/hiramatsu_oka.hpp"

namespace bpmcal::calib {

std::array<double, TestOutcome::kFields> TestOutcome::to_array() const {
  return {valid ? 1.0 : 0.0, broken ? 1.0 : 0.0, height_m, mass_kg, critical_force_N, strength_Pa,
          compression_at_break, secant_stiffness_N_per_m, t10_percent, largest_fragment, broken_bonds, bonds,
          steps, mass_scale, curve.ok ? 1.0 : 0.0, curve.secant_stiffness_Pa, curve.tangent_stiffness_Pa,
          curve.work_to_break_J, curve.specific_energy_J_per_kg, curve.shape[0], curve.shape[1], curve.shape[2],
          static_cast<double>(curve.load_drops), curve.largest_drop};
}

TestOutcome TestOutcome::from_array(const std::array<double, kFields>& a) {
  TestOutcome o;
  o.valid = a[0] != 0.0;
  o.broken = a[1] != 0.0;
  o.height_m = a[2];
  o.mass_kg = a[3];
  o.critical_force_N = a[4];
  o.strength_Pa = a[5];
  o.compression_at_break = a[6];
  o.secant_stiffness_N_per_m = a[7];
  o.t10_percent = a[8];
  o.largest_fragment = a[9];
  o.broken_bonds = a[10];
  o.bonds = a[11];
  o.steps = a[12];
  o.mass_scale = a[13];
  o.curve.ok = a[14] != 0.0;
  o.curve.secant_stiffness_Pa = a[15];
  o.curve.tangent_stiffness_Pa = a[16];
  o.curve.work_to_break_J = a[17];
  o.curve.specific_energy_J_per_kg = a[18];
  o.curve.shape = {a[19], a[20], a[21]};
  o.curve.load_drops = static_cast<int>(a[22]);
  o.curve.largest_drop = a[23];
  return o;
}

TestOutcome outcome_of(const SpbResult& r, const DetectionOptions& detection) {
  TestOutcome o;
  o.mass_kg = r.mass_kg;
  o.t10_percent = r.t10;
  o.largest_fragment = r.fragments.largest_mass_fraction;
  o.broken_bonds = static_cast<double>(r.broken_bonds);
  o.bonds = static_cast<double>(r.bonds);
  o.steps = static_cast<double>(r.press.steps);
  o.mass_scale = r.mass_scale;
  if (!r.press.ok || !r.press.contact) return o;
  const BreakageResult b = detect_breakage(r.record, detection, r.press.height_m);
  if (!b.contact) return o;
  o.valid = true;
  o.broken = b.broken;
  o.height_m = r.press.height_m;
  o.critical_force_N = b.critical_force_N;
  o.strength_Pa = hiramatsu_oka_strength(b.critical_force_N, o.height_m);
  o.compression_at_break = b.compression_at_break;
  o.secant_stiffness_N_per_m = b.secant_stiffness_N_per_m;
  o.curve = curve_features(r.record, b, o.height_m, o.mass_kg, detection);
  return o;
}

}  // namespace bpmcal::calib
