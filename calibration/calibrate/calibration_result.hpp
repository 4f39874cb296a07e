#pragma once
// CalibrationResult: everything a finished `bpmcal calibrate` knows about its result, as one
// type. The run fills it (calibration_run.cpp), calibration.json serialises it (to_json), and the
// report reads it back with the same code (from_json); the terminal's summary is printed from
// it alone (calibration_summary.hpp). Values are in SI (the spec's units: Pa, N/m3, -); display
// units are the printer's business.
//
// The parameters list holds the spec's free parameters in spec order; parameters the screening
// fixed carry active = false and no standard error. Indices into that list are not stored: a
// parameter is named wherever another part refers to it.
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "calibration/calibrate/calibration_targets.hpp"
#include "calibration/calibrate/prediction_check.hpp"

namespace bpmcal::calib {

inline constexpr const char* kCalibrationFormat = "bpmcal calibration 1";

struct CalibrationProvenance {
  std::string dataset;          // the lab data set folder, as given
  std::string dataset_name;     // its dataset.toml name
  std::string dataset_sha256;   // of the whole folder (io::sha256_tree)
  std::string spec_file, spec_sha256, spec_text;
  std::string bpmcal_version;
  std::string seed;             // the plan seed, as text (64-bit)
  int tests_per_evaluation = 0;
  std::string validation_seed;  // "" when stage 4 did not run
  int validation_tests_per_candidate = 0;
  int validation_evaluations = 0;
  std::string templates;        // names, ", "-joined
  int evaluations = 0;
  int virtual_tests_simulated = 0;
  int bed_tests_simulated = 0;
  int tests_in_store_at_start = 0;
  int ranks = 1;
  std::optional<double> run_time_s;  // wall time of the campaign (s)
  std::string date;                  // UTC, YYYY-MM-DD
};

// Where an active value would be with one fixed parameter at an end of its range
// (ScreeningResult::dependence).
struct ParameterDependence {
  std::string parameter;        // the fixed one
  double coded_per_coded = 0;   // shift of the active value's coded level per coded unit
  double at_low = 0, at_high = 0;  // the active value with the fixed one at its low / high end
};

struct ParameterResult {
  std::string name, units;  // units as in the spec ("Pa", "N/m3", "-")
  double value = 0;         // calibrated value
  double coded = 0;         // its coded level in [-1, 1] over [low, high]
  double low = 0, high = 0;
  std::string scale;        // "linear" or "log" (coding of the range)
  bool active = false;      // kept free by the screening
  std::string screening;    // the screening decision, as text
  double standard_error = std::nan("");  // NaN when the refinement gave none
  bool identifiable = false;
  // How many times all the rocks would put the 95 % interval within +-10 % (NaN: not given).
  double rocks_factor = std::nan("");
  std::string at_range_end;  // "lower", "upper" or "" (active parameters only)
  bool dependence_known = false;  // the screening's linear model gave the two below (active only)
  double fixed_range_error = std::nan("");  // the spread the fixed ranges put on it
  std::vector<ParameterDependence> depends_on;  // one per fixed parameter (active only)
};

struct TargetResult {
  TargetKind kind = TargetKind::mean_strength;
  std::string name, units;
  double weight = 1, measured = 0, achieved = 0;
  double residual = 0;        // (achieved - measured) / measured; distance targets: achieved
  double standard_error = 0;  // of the simulated statistic (relative), NaN when not given
};

// A strongly correlated pair: the data fix a x b^exponent (parameter_ridge.hpp).
struct RidgeResult {
  std::string a, b;
  double correlation = 0, exponent = 0, value = 0;
  double relative_se = 0, relative_se_a = 0, relative_se_b = 0;
};

// The bed targets' measured and simulated curves at the result (present when the spec has [bed]).
struct BedResultSection {
  std::string spec, dataset, dataset_sha256, record, best_dir;
  double energy_J_kg = 0, measured_t10_percent = 0, simulated_t10_percent = 0;
  bool energy_reached = false;
  double simulated_energy_J_kg = 0, t10_reference_mm = 0;
  double force_distance = 0, product_distance = 0;
  int broken_bonds = 0, bonds = 0;
  std::vector<double> strains, measured_force_N, simulated_force_N, sieves_mm, measured_passing_percent,
      simulated_passing_percent;
};

struct ResponseSummary {
  std::string response;       // a target name or "objective"
  double lenth_margin = 0;    // Lenth's margin of error ME of the main effects
  int substituted_runs = 0;   // failed runs replaced before the analysis
  std::string substituted_by; // "" when none
  std::vector<std::pair<std::string, double>> main_effects;  // parameter, effect
};

struct WeightedEffect {
  std::string parameter;
  double total = 0, unexplained = 0;
  bool active = false;
  double bootstrap_fraction = std::nan("");  // share of resamples that freed it
};

struct ScreeningSummary {
  bool ran = false;
  std::string design;
  std::vector<ResponseSummary> responses;
  double min_effect = 0;
  std::vector<WeightedEffect> weighted_effects;
  int bootstrap_resamples = 0;
  std::vector<std::pair<std::vector<std::string>, double>> bootstrap_sets;  // active set, fraction
};

struct FittingRound {
  int iteration = 0;
  std::string method;
  double radius = 0, predicted = 0, achieved = 0;
  int evaluation = 0;
  bool improved = false;
};

// A polynomial surrogate in the coded active parameters u (fitting.active order). It predicts
// ln(target), except distance targets, predicted directly.
struct SurrogateTerm {
  std::string label;        // "1", "A", "AB", "A^2" (doe/model_terms.hpp)
  std::vector<int> powers;  // per active parameter
  double coef = 0;
};

struct SurrogateSummary {
  std::string target;
  double r2 = 0, r2_pred = 0;
  int points = 0;
  std::string order;  // "quadratic", "linear" or "constant"
  std::vector<SurrogateTerm> terms;
  double predict(const std::vector<double>& u) const;  // sum of coef * prod u_j^p_j
};

struct FittingSummary {
  bool present = false;
  bool direct_search = false;
  std::string note;
  std::vector<std::string> active;  // names, in surrogate-letter order
  std::vector<FittingRound> rounds;
  std::vector<SurrogateSummary> surrogates;
  // The adequacy threshold the run used (the spec's fitting.min_r2); NaN in files written
  // before it was recorded.
  double min_r2 = std::nan("");
};

struct CandidateSummary {
  int evaluation = 0;
  std::string stage;
  double plan_objective = 0, validation_objective = 0, pooled_objective = 0;
  bool chosen = false;
  int model = 0;  // index into ValidationSummary::models
};

// An active set fitted ([screening] models).
struct ModelSummary {
  std::vector<std::string> active;
  double bootstrap_fraction = 0, best_pooled_objective = 0;
  bool chosen = false;
};

// The result as the minimum of the targets' planes (surface_minimum.hpp).
struct SurfaceSummary {
  bool present = false, computed = false, used = false;
  bool enabled = true;  // the spec's [validation] surface
  std::string reason;
  int points = 0;
  double tie_break = 0, scatter_log = std::nan(""), scatter_objective = std::nan("");
  double predicted_objective = std::nan(""), candidate_predicted_objective = std::nan("");
  double pooled_objective = std::nan("");
  int candidate_evaluation = 0;
  double candidate_pooled_objective = std::nan("");
};

struct ValidationSummary {
  bool present = false;
  bool ran = false;
  int tests_per_candidate = 0;
  std::vector<CandidateSummary> candidates;
  SurfaceSummary surface;
  std::vector<ModelSummary> models;
};

struct NamedValue {
  std::string name;
  double value = 0;
};

struct RefinementSummary {
  bool present = false;
  bool ran = false, covariance = false;
  std::string summary;
  double start_objective = 0, end_objective = 0;
  // The covariance's Jacobian (regression_jacobian.hpp); "" when the file does not say.
  std::string jacobian_method;
  int jacobian_points = 0;
  double jacobian_radius = std::nan(""), jacobian_scatter = std::nan("");
  double jacobian_radius_requested = 0;  // the spec's [refinement] jacobian_radius
  std::vector<NamedValue> central_standard_errors, near_standard_errors, region_standard_errors;
  int region_points = 0;
};

// The posterior of the free parameters (posterior_stage.hpp): marginal intervals, the
// combinations the data fix, what each target tells, and the emulators behind it.
struct EmulatorSummary {
  std::string target;
  int points = 0;
  double predicted_r2 = std::nan("");  // leave-one-out
  int interior_points = 0;             // those not at a corner of the coded box
  double interior_predicted_r2 = std::nan("");  // leave-one-out over them (posterior_stage.hpp)
  double independent_noise_fraction = std::nan("");  // lambda: the part of the batches' noise independent between evaluations (gp_emulator.hpp)
};

struct PosteriorParameter {
  std::string name, units;
  double median = 0, lower95 = 0, upper95 = 0;  // natural units
  double prior_fraction = 0;  // the 95 % interval's share of the range (coded)
  bool not_identified = false;
};

struct PosteriorDirection {
  std::string text;                    // "sigma_c^1 x radius_multiplier^2.4 to +-5 %"
  std::vector<NamedValue> exponents;   // of ln parameter, the largest 1
  double relative_half_width95 = 0, prior_fraction = 0;
  bool not_identified = false;
};

// The best-known product of a named group of parameters (posterior_summary.hpp,
// ParameterCombination): "strength" (sigma_c with the bond's size and shear ratio) and
// "stiffness" (the contact modulus with kn).
struct PosteriorCombination {
  std::string label, text;
  std::vector<NamedValue> exponents;  // of each parameter, the lead's 1
  std::vector<std::string> linear;    // those entering as exp(e theta) instead of theta^e
  double median = 0, lower95 = 0, upper95 = 0;  // of the product (natural units' product)
  double relative_half_width95 = 0;
  // The same group's best-known product with the lab's errors alone (posterior_stage.hpp, "The
  // lab's floor"): how narrow more evaluations could make it; NaN when not computed.
  double lab_floor_half_width95 = std::nan("");
};

// The anchor's measurement of the batch's shared offset of one target (posterior_stage.hpp), in
// ln units: the batch's ln target at the result, the fresh rocks', and the offset's posterior.
struct AnchorOffsetEntry {
  std::string target;
  bool used = false;
  double batch_ln = std::nan(""), fresh_ln = std::nan(""), fresh_se_ln = std::nan("");
  double prior_se = std::nan(""), offset = std::nan(""), offset_se = std::nan("");
};

struct PosteriorSection {
  bool present = false, ran = false;
  std::string message;
  std::vector<EmulatorSummary> emulators;
  std::vector<PosteriorParameter> parameters;
  std::vector<std::vector<double>> correlation;  // parameters x parameters (coded)
  std::vector<PosteriorDirection> directions;    // best known first
  std::vector<std::string> information_targets;  // rows of the two matrices below
  std::vector<std::vector<double>> sensitivity;  // targets x parameters: |d mu / du| / sd
  std::vector<std::vector<double>> variance_reduction;  // targets x parameters
  int samples = 0, added_evaluations = 0;
  double acceptance_rate = std::nan(""), max_r_hat = std::nan("");
  // Issue 25's identification block: the named combinations and the sampler's convergence.
  std::vector<PosteriorCombination> combinations;
  std::vector<NamedValue> r_hat, effective_sample_size;  // per parameter
  double min_effective_sample_size = std::nan("");
  double floor_max_r_hat = std::nan("");   // the lab's floor's own sampler; NaN: not run
  int anchor_tests = 0;                    // 0: no anchor ran
  std::vector<AnchorOffsetEntry> anchor;
};

struct HistoryEntry {
  int evaluation = 0;
  std::string stage;
  double objective = 0;            // NaN when the evaluation failed (null in the file)
  std::vector<double> parameters;  // natural values in CalibrationResult::parameters order; empty when not known
};

struct CalibrationResult {
  std::string name, description;
  CalibrationProvenance provenance;
  std::vector<ParameterResult> parameters;
  std::vector<NamedValue> fixed;  // the spec's fixed parameters
  double mass_scale = 1;
  // The correlation of the active parameters' estimates.
  std::vector<std::string> correlation_parameters;
  std::vector<std::vector<double>> correlation;
  std::string correlation_note;
  std::vector<RidgeResult> ridges;
  std::vector<TargetResult> targets;
  double objective = 0;
  int best_evaluation = 0;
  std::string best_stage;
  int tests_behind_targets = 0;  // 0: not recorded (the plan's tests)
  std::optional<BedResultSection> bed;
  ScreeningSummary screening;
  FittingSummary fitting;
  ValidationSummary validation;
  RefinementSummary refinement;
  PosteriorSection posterior;
  std::vector<HistoryEntry> history;
  int best_mismatches = 0;  // re-run tests of best/ or best_bed/ that differ from the stored ones
  // The prediction check on unseen rocks (prediction_check.hpp); present = false in files
  // written before it.
  PredictionCheck prediction;

  const ParameterResult* parameter(const std::string& name) const;
  bool history_has_parameters() const;
};

// calibration.json, both ways. The reader refuses a file that is not a calibration result (its
// path and the key in the message) and accepts files without the optional sections older
// versions did not write.
std::string calibration_json_text(const CalibrationResult& r);
void write_calibration_json(const std::filesystem::path& file, const CalibrationResult& r);
CalibrationResult parse_calibration_json(const std::string& text, const std::string& file);
CalibrationResult read_calibration_json(const std::filesystem::path& file);

// A column header of history.csv: the name and the SI unit written out ("kn_N_per_m3",
// "sigma_c_Pa", "ks_ratio_1"; "%" as "pct"): one convention for every column.
std::string history_column(const std::string& name, const std::string& units);

}  // namespace bpmcal::calib
