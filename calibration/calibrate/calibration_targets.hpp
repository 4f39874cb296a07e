#pragma once
// The targets of an SPB calibration, computed by the lab-data code alike on the measured data set
// and on the virtual tests of one parameter set (DESIGN.md: "make the two sets of records
// statistically indistinguishable"):
//
//   mean_strength        mean Hiramatsu-Oka strength of the broken rocks (Pa), thesis Eq. 19
//   weibull_modulus      Weibull shape of the strengths, unbroken rocks right-censored (-)
//   weibull_scale        Weibull scale (Pa)
//   median_compression   median compression ratio at breakage (-), thesis 5.2
//   median_stiffness     median secant stiffness to breakage (N/m)
//   compression_distance Wasserstein-1 distance between the measured and simulated distributions
//                        of the compression ratio at breakage, divided by the measured median (-):
//                        a smooth stand-in for the median when the simulated distribution has
//                        two humps (the median then jumps between them; docs/calibration.md, "Targets")
//   strength_distance    Wasserstein-1 distance between the measured and simulated strength
//                        distributions (broken rocks), divided by the measured mean (-)
//   bed_force_curve      RMS relative piston-force error at fixed bed strains (-), a distance
//   bed_product_curve    RMS error of the product's passing fraction at the lab sieves (-), a distance
//   bed_t10              t10 (%) at the lab bed record's specific energy
//   secant_stiffness     mean size-normalised secant stiffness F / (delta D) to 50 % of Fc (Pa)
//   tangent_stiffness    mean size-normalised tangent stiffness at 50 % of Fc (Pa)
//   specific_energy      median work to breakage per unit rock mass (J/kg)
//   curve_shape          mean F / Fc at delta / delta_c = 0.5 (-): 0.354 for a Hertzian curve,
//                        0.5 for a linear one, lower for a start softened by crumbling
// The four curve targets (calibration/labdata/curve_features.hpp, thesis 2.3, 5.1, Figure 39)
// read every broken rock's curve features, computed by the same code on the lab's records and
// on the virtual ones (TestOutcome::curve); their standard errors are the features' bootstrap
// errors over the rocks (median_se, mean_se of CurveFeatureSummary).
// The bed targets compare one virtual bed test (the spec's [bed] table, calibration/protocols/
// bed_target.hpp) with one lab bed record; the evaluator supplies them as a BedAchieved.
//
// Residuals: relative, r = (simulated - measured) / measured (the distance is its own residual),
// the objective sum w r^2. For uncertainty, each residual also has a standard error (measured
// and simulated sampling error combined), so that r / se are the standardised residuals whose
// least-squares covariance gives the parameters' standard errors (calibration/calibrate/README).
#include <string>
#include <vector>

#include "calibration/calibrate/virtual_test_outcome.hpp"
#include "calibration/labdata/dataset_statistics.hpp"

namespace bpmcal::calib {

enum class TargetKind { mean_strength, weibull_modulus, weibull_scale, median_compression, median_stiffness,
                        strength_distance, bed_force_curve, bed_product_curve, bed_t10, compression_distance,
                        secant_stiffness, tangent_stiffness, specific_energy, curve_shape };
inline constexpr int kTargetKinds = 14;
const char* target_name(TargetKind k);
const char* target_units(TargetKind k);   // of the value in SI ("Pa", "-", "N/m")
bool parse_target(const std::string& s, TargetKind& k);
std::string target_names();
// A distance is zero at a perfect fit: its residual is its value (measured 0), and surrogates
// model it as it is (not its log).
bool target_is_distance(TargetKind k);
// Needs the spec's [bed] table (a virtual bed test per evaluation).
bool target_is_bed(TargetKind k);

// The statistics of one set of rocks that the targets read.
struct StrengthSample {
  int n = 0, broken = 0, censored = 0;
  std::vector<double> strengths_Pa;    // broken rocks, sorted
  std::vector<double> censored_Pa;     // unbroken rocks' lower bounds
  double mean_strength = kNaN, sd_strength = kNaN;
  WeibullFit weibull;
  double median_compression = kNaN, sd_compression = kNaN;
  std::vector<double> compressions;    // compression ratios at breakage (-), sorted
  double median_stiffness = kNaN, sd_stiffness = kNaN;
  std::vector<double> stiffnesses;     // secant stiffnesses to breakage (N/m), sorted
  int n_compression = 0, n_stiffness = 0;
  std::vector<CurveFeatures> curves;   // broken rocks' curve features
  CurveFeatureSummary curve;           // their batch statistics with bootstrap errors
};

StrengthSample sample_of(const DatasetAnalysis& measured);
StrengthSample sample_of(const std::vector<TestOutcome>& simulated);

// Wasserstein-1 distance between two empirical distributions (sorted samples): the integral of
// |F1^-1(p) - F2^-1(p)| over p, exact for step quantile functions.
double wasserstein1(const std::vector<double>& a_sorted, const std::vector<double>& b_sorted);

// Standard error of the median of a sorted sample from its order statistics, distribution-free:
// the half-width of the order-statistic 95 % interval, x[n/2 + 0.98 sqrt(n)] - x[n/2 - 0.98
// sqrt(n)], over 2 x 1.96, which tends to the median's asymptotic 1 / (2 f(m) sqrt(n)) (f the
// density at the median). Where a sample's median falls in the gap between two humps (the
// virtual rocks' compressions at breakage; docs/calibration.md, "Targets") f(m) is small and this error large,
// where the normal-theory sqrt(pi / 2) sd / sqrt(n) would make it small. NaN below 5 values.
double median_standard_error(const std::vector<double>& sorted);

struct TargetWeight {
  TargetKind kind;
  double weight = 1.0;
};

struct TargetRow {
  TargetKind kind;
  double weight = 0.0;
  double measured = kNaN, achieved = kNaN;
  double residual = kNaN;  // relative (or the distance itself)
  double se = kNaN;        // standard error of the residual
  // The two parts of se, in the target's units: the measured statistic's sampling error and the
  // simulated one's (from the evaluation's own rocks); the emulator models the second as noise.
  double measured_se = kNaN, achieved_se = kNaN;
};

struct TargetEvaluation {
  std::vector<TargetRow> rows;   // in the order of the weights
  double objective = kNaN;       // sum w r^2; a failed target counts as r = kFailedResidual
  bool complete = true;          // every target computable
};

// A target that cannot be computed (fewer than 3 broken rocks) counts as this residual.
inline constexpr double kFailedResidual = 3.0;

// The bed test's share of one evaluation (calibration/calibrate/bed_target.hpp's BedComparison).
struct BedAchieved {
  double force_distance = kNaN, product_distance = kNaN;
  double t10_percent = kNaN;           // simulated, at the lab energy
  double measured_t10_percent = kNaN;  // the lab record's
};

// `bed` may be null when no bed target is weighted; a bed target without it fails.
TargetEvaluation evaluate_targets(const StrengthSample& measured, const StrengthSample& simulated,
                                  const std::vector<TargetWeight>& weights, const BedAchieved* bed = nullptr);

}  // namespace bpmcal::calib
