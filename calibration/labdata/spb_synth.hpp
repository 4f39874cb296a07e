#pragma once
// The synthetic SPB data set generator (`bpmcal data synth`): a reconstruction of the thesis's
// 116 tests (section 5.1), whose curves were not published, from what the thesis does state.
//
// One rock, in order of drawing (each rock has its own three streams derived from the seed:
// parameters, pump strokes, noise, so that changing one rock's curve length never shifts the
// draws of another):
//  - height D (plate gap at the contact threshold): log-normal, truncated to [min, max];
//  - mass = density * shape_factor * D^3, shape factor log-normal (irregular rocks lying on
//    their flattest side: a sphere would be pi/6);
//  - strength: two-parameter Weibull with modulus m and a mild size effect on the scale,
//    sigma_0 (D / D_ref)^size_effect_exponent; Fc = sigma pi D^2 / 2.8 (thesis Eq. 19);
//  - compression at failure (from contact) log-normal, at least failure_strain_min; a rock
//    whose failure lies beyond the compression limit is not broken (right-censored);
//  - loading law F = A x^n (x plate travel beyond touch, n = 1.5 Hertz-like seating), A chosen
//    so that F = threshold at the height D and F = Fc at the failure compression;
//  - manual pump: strokes of a jittered period, each moving the plate by a jittered fraction of
//    D on a (1 - cos) profile during the first `stroke_duty` of the period; between strokes the
//    force relaxes towards `relaxation` below the elastic value (time constant relaxation_time);
//  - local crumbling (with probability p_crumbling): 1-3 small sudden drops at low force;
//  - sequential fracture (with probability p_sequential): a chip (a larger drop) at a fraction
//    of Fc before the main fracture, then reloading;
//  - main fracture: the first sample whose force reaches Fc is the last one before the fall;
//    its noise-free force is the true critical force (Fc plus at most one sample's rise); the
//    force then falls to a residual fraction;
//  - noise: normal, sd = noise_N + noise_rel * F on force, displacement_noise on displacement;
//    values quantised to 0.1 N, 1 um, the sample clock exact.
// Curve model 2 (--curve-model 2; model 1 is the set as first shipped, kept bit for bit) adds
// what real SPB curves show, each feature with its source in the thesis (sources and values in
// data/spb/kallered-synthetic/SOURCES.md and spb_synth.cpp):
//  - seating: the loading law softened at the start, F = A x^n (1 - a exp(-x / x_s)), sharp
//    contact points carrying less at low load until they have crumbled flat (thesis 2.3);
//  - contact crumbling (with probability p_contact_crumbling): 1-4 sudden drops at low force,
//    the sharp contact points crumbling in the initial phase of the compression (thesis 2.3);
//  - reloading after a chip at a reduced stiffness, the chipped rock reloaded "with subsequent
//    local damage" (thesis 5.1);
//  - operator pauses: a stroke followed by a dwell of several periods (with probability
//    p_pause), over which the force relaxes further (a slow part, relaxation_slow), the manual
//    pump's "semi-continuous" loading and its staircase (thesis 5.1, Figure 39).
// Its extra draws come from a fourth stream per rock, so the rocks keep their heights,
// strengths, failure compressions, chips and strokes of model 1.
// Finally all strengths are multiplied by one factor so that the mean Hiramatsu-Oka strength of
// the broken rocks, as `bpmcal data stats` computes it from the written curves, equals
// target_mean_strength to 4 decimals in MPa (a few fixed-point iterations; the factor is echoed).
#include <cstdint>
#include <string>
#include <vector>

#include "calibration/labdata/spb_record.hpp"

namespace bpmcal::calib {

struct SynthOptions {
  std::uint64_t seed = 20120601;
  int count = 116;                          // thesis 5.1: 116 tests
  std::string name = "kallered-synthetic";
  double density_kg_m3 = 2630.0;            // thesis: rock density 2630 kg/m3
  double height_median_m = 25e-3;           // (m)
  double height_sigma_ln = 0.20;            // (-)
  double height_min_m = 15e-3;              // (m)
  double height_max_m = 45e-3;              // (m)
  double shape_factor_median = 0.9;         // (-) mass / (density D^3)
  double shape_factor_sigma_ln = 0.20;      // (-)
  double weibull_modulus = 2.5;             // (-)
  double strength_scale_Pa = 15e6;          // (Pa) before the final rescaling
  double size_effect_exponent = -0.3;       // (-) scale ~ (D/D_ref)^this
  double reference_height_m = 25e-3;        // (m)
  double target_mean_strength_Pa = 13.29e6; // (Pa) thesis 5.1
  double failure_strain_median = 0.04;      // (-) compression at failure, from contact
  double failure_strain_sigma_ln = 0.50;    // (-)
  double failure_strain_min = 0.01;         // (-)
  double hertz_exponent = 1.5;              // (-) F ~ x^n
  double stroke_period_s = 1.0;             // (s)
  double stroke_period_jitter = 0.2;        // (-) uniform +-
  double stroke_duty = 0.5;                 // (-) moving fraction of a period
  double stroke_strain = 0.006;             // (-) plate travel per stroke / D
  double stroke_strain_jitter = 0.3;        // (-) uniform +-
  double relaxation = 0.02;                 // (-) force lost during a long dwell
  double relaxation_time_s = 0.25;          // (s)
  double p_crumbling = 0.5;                 // (-)
  double crumble_force_min = 0.05, crumble_force_max = 0.35;  // (-) of Fc
  double crumble_drop_min = 0.03, crumble_drop_max = 0.10;    // (-)
  double p_sequential = 0.3;                // (-)
  double chip_force_min = 0.45, chip_force_max = 0.85;        // (-) of Fc
  double chip_drop_min = 0.10, chip_drop_max = 0.25;          // (-)
  double residual_min = 0.02, residual_max = 0.10;            // (-) of Fc after fracture
  double post_break_s = 0.3;                // (s) logged after the fracture
  double noise_N = 2.0;                     // (N) force noise sd, constant part
  double noise_rel = 0.002;                 // (-) force noise sd, proportional part
  double displacement_noise_m = 1e-6;       // (m) sd
  double sample_rate_Hz = 50.0;             // (Hz)
  double contact_threshold_N = 50.0;        // (N) thesis 5.1
  double compression_limit = 0.10;          // (-) thesis 5.1
  bool rescale = true;                      // apply the final mean-strength rescaling
  int curve_model = 1;                      // 1: as first shipped; 2: the features below
  // Curve model 2 (thesis 2.3, 5.1, Figure 39; SOURCES.md).
  double seat_softening = 0.6;              // (-) a: stiffness deficit at touch
  double seat_strain = 0.01;                // (-) x_s / D: travel over which the deficit fades
  double p_contact_crumbling = 0.7;         // (-)
  double contact_crumble_force_min = 0.03, contact_crumble_force_max = 0.20;  // (-) of Fc
  double contact_crumble_drop_min = 0.08, contact_crumble_drop_max = 0.25;    // (-)
  double chip_reload_stiffness_min = 0.70, chip_reload_stiffness_max = 0.95;  // (-) A after a chip / before
  double p_pause = 0.12;                    // (-) per stroke
  double pause_min = 1.0, pause_max = 4.0;  // (-) extra dwell, in stroke periods
  double relaxation_slow = 0.02;            // (-) further force lost over a long dwell
  double relaxation_slow_time_s = 2.0;      // (s)
};

// What the generator knows and a detector has to find.
struct SynthTruth {
  bool broken = false;
  std::size_t peak_index = 0;        // sample of the main fracture (broken only)
  double critical_force_N = kNaN;    // true Fc (the would-be Fc for unbroken rocks)
  double strength_Pa = kNaN;         // Hiramatsu-Oka strength from true Fc and D
  std::string mode;                  // "single", "sequential", "unbroken"
  int crumbles = 0;                  // local crumbling events before fracture
  int contact_crumbles = 0;          // curve model 2: early crumbling of the contact points
  bool chip = false;
};

struct SynthResult {
  Dataset dataset;
  std::vector<SynthTruth> truth;
  double strength_factor = 1.0;      // the final rescaling applied to strength_scale_Pa
  std::string command;               // the regeneration command line
};

// One rock's record for a given strength factor (exposed for the detection tests).
SpbRecord synth_record(const SynthOptions& opt, int index, double strength_factor, SynthTruth* truth);

SynthResult synthesize_dataset(const SynthOptions& opt);

// The command line that regenerates a data set with these options (non-default ones spelled).
std::string synth_command(const SynthOptions& opt, const std::string& out);

}  // namespace bpmcal::calib
