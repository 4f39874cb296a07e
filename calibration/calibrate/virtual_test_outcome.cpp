#include "calibration/calibrate/virtual_test_outcome.hpp"

#include "calibration/labdata/hiramatsu_oka.hpp"

namespace bpmcal::calib {

namespace {

double flag(bool b) { return b ? 1.0 : 0.0; }

// Captureless lambdas: plain function pointers, no virtual call per field.
const std::array<OutcomeField, TestOutcome::kFields> kOutcomeFields = {{
    {"valid", [](const TestOutcome& o) { return flag(o.valid); }, [](TestOutcome& o, double v) { o.valid = v != 0.0; }},
    {"broken", [](const TestOutcome& o) { return flag(o.broken); }, [](TestOutcome& o, double v) { o.broken = v != 0.0; }},
    {"height_m", [](const TestOutcome& o) { return o.height_m; }, [](TestOutcome& o, double v) { o.height_m = v; }},
    // Named for the rock's (envelope) mass: a store of the spheres' mass is refused on --resume.
    {"rock_mass_kg", [](const TestOutcome& o) { return o.mass_kg; }, [](TestOutcome& o, double v) { o.mass_kg = v; }},
    {"critical_force_N", [](const TestOutcome& o) { return o.critical_force_N; },
     [](TestOutcome& o, double v) { o.critical_force_N = v; }},
    {"strength_Pa", [](const TestOutcome& o) { return o.strength_Pa; }, [](TestOutcome& o, double v) { o.strength_Pa = v; }},
    {"compression_at_break", [](const TestOutcome& o) { return o.compression_at_break; },
     [](TestOutcome& o, double v) { o.compression_at_break = v; }},
    {"secant_stiffness_N_per_m", [](const TestOutcome& o) { return o.secant_stiffness_N_per_m; },
     [](TestOutcome& o, double v) { o.secant_stiffness_N_per_m = v; }},
    {"t10_percent", [](const TestOutcome& o) { return o.t10_percent; }, [](TestOutcome& o, double v) { o.t10_percent = v; }},
    {"largest_fragment", [](const TestOutcome& o) { return o.largest_fragment; },
     [](TestOutcome& o, double v) { o.largest_fragment = v; }},
    {"broken_bonds", [](const TestOutcome& o) { return o.broken_bonds; }, [](TestOutcome& o, double v) { o.broken_bonds = v; }},
    {"bonds", [](const TestOutcome& o) { return o.bonds; }, [](TestOutcome& o, double v) { o.bonds = v; }},
    {"steps", [](const TestOutcome& o) { return o.steps; }, [](TestOutcome& o, double v) { o.steps = v; }},
    {"mass_scale", [](const TestOutcome& o) { return o.mass_scale; }, [](TestOutcome& o, double v) { o.mass_scale = v; }},
    {"curve_ok", [](const TestOutcome& o) { return flag(o.curve.ok); }, [](TestOutcome& o, double v) { o.curve.ok = v != 0.0; }},
    {"curve_secant_stiffness_Pa", [](const TestOutcome& o) { return o.curve.secant_stiffness_Pa; },
     [](TestOutcome& o, double v) { o.curve.secant_stiffness_Pa = v; }},
    {"curve_tangent_stiffness_Pa", [](const TestOutcome& o) { return o.curve.tangent_stiffness_Pa; },
     [](TestOutcome& o, double v) { o.curve.tangent_stiffness_Pa = v; }},
    {"curve_work_to_break_J", [](const TestOutcome& o) { return o.curve.work_to_break_J; },
     [](TestOutcome& o, double v) { o.curve.work_to_break_J = v; }},
    {"curve_specific_energy_J_per_kg", [](const TestOutcome& o) { return o.curve.specific_energy_J_per_kg; },
     [](TestOutcome& o, double v) { o.curve.specific_energy_J_per_kg = v; }},
    {"curve_shape_25", [](const TestOutcome& o) { return o.curve.shape[0]; }, [](TestOutcome& o, double v) { o.curve.shape[0] = v; }},
    {"curve_shape_50", [](const TestOutcome& o) { return o.curve.shape[1]; }, [](TestOutcome& o, double v) { o.curve.shape[1] = v; }},
    {"curve_shape_75", [](const TestOutcome& o) { return o.curve.shape[2]; }, [](TestOutcome& o, double v) { o.curve.shape[2] = v; }},
    {"curve_load_drops", [](const TestOutcome& o) { return static_cast<double>(o.curve.load_drops); },
     [](TestOutcome& o, double v) { o.curve.load_drops = static_cast<int>(v); }},
    {"curve_largest_drop", [](const TestOutcome& o) { return o.curve.largest_drop; },
     [](TestOutcome& o, double v) { o.curve.largest_drop = v; }},
}};

}  // namespace

const std::array<OutcomeField, TestOutcome::kFields>& outcome_fields() { return kOutcomeFields; }

std::string outcome_schema() {
  std::string s;
  for (const auto& f : kOutcomeFields) s += (s.empty() ? "" : ",") + std::string(f.name);
  return s;
}

std::array<double, TestOutcome::kFields> TestOutcome::to_array() const {
  std::array<double, kFields> a{};
  for (std::size_t k = 0; k < kFields; ++k) a[k] = kOutcomeFields[k].get(*this);
  return a;
}

TestOutcome TestOutcome::from_array(const std::array<double, kFields>& a) {
  TestOutcome o;
  for (std::size_t k = 0; k < kFields; ++k) kOutcomeFields[k].set(o, a[k]);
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
