#pragma once
// Hiramatsu & Oka (1966) tensile strength of an irregular rock crushed between two plates,
// thesis Eq. 19: sigma = 2.8 Fc / (pi D^2), D the distance between the loading points (the
// plate gap at contact).
#include <numbers>

namespace bpmcal::calib {

// force_N: critical force (N); height_m: D (m). Returns Pa.
inline double hiramatsu_oka_strength(double force_N, double height_m) {
  return 2.8 * force_N / (std::numbers::pi * height_m * height_m);  // thesis Eq. 19
}

// The inverse: the force that a rock of height D breaks at for strength sigma (Pa).
inline double hiramatsu_oka_force(double strength_Pa, double height_m) {
  return strength_Pa * std::numbers::pi * height_m * height_m / 2.8;  // thesis Eq. 19 solved for Fc
}

}  // namespace bpmcal::calib
