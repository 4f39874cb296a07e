#pragma once
// CampaignView: what a report shows of a calibration campaign — the output folder of
// `bpmcal calibrate` (calibration.json, history.csv; calibration/calibrate/calibration_run.cpp
// writes them). Values stay in the file's units (SI: Pa, N/m3, ...); the campaign section picks
// display units. Filled by campaign_adapter.hpp, or by hand in tests.
#include <optional>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace bpmcal::reports {

// Targets whose value is a distance (zero at a perfect fit): the residual is the value itself and
// the surrogate models it directly (calibration/calibrate/calibration_targets.hpp).
inline bool is_distance_target(const std::string& name) {
  return name == "strength_distance" || name == "compression_distance" || name == "bed_force_curve" || name == "bed_product_curve";
}

struct CampaignParameter {
  std::string name, units;  // units as in the spec ("Pa", "N/m3", "-")
  double value = 0;         // calibrated value
  double coded = 0;         // its coded level in [-1, 1] over [low, high]
  double low = 0, high = 0;
  std::string scale;        // "linear" or "log" (coding of the range)
  bool active = false;      // kept free by the screening
  std::string screening;    // the screening decision, as text
  double standard_error = 0;  // NaN when the refinement gave none
  bool identifiable = false;
  // How many times all the rocks would put the 95 % interval within +-10 % (NaN: not given,
  // as in files written before the field existed).
  double rocks_factor = std::nan("");
};

struct CampaignTarget {
  std::string name, units;
  double weight = 1, measured = 0, achieved = 0;
  double residual = 0;        // (achieved - measured) / measured; strength_distance: achieved
  double standard_error = 0;  // of the simulated statistic (relative), NaN when not given
};

struct ScreeningResponseView {
  std::string response;       // a target name or "objective"
  double lenth_margin = 0;    // Lenth's margin of error ME of the main effects (NaN: not given)
  int substituted_runs = 0;   // failed runs replaced before the analysis
  std::vector<std::pair<std::string, double>> main_effects;  // parameter, effect
};

struct FittingRoundView {
  int iteration = 0;
  std::string method;
  double radius = 0, predicted = 0, achieved = 0;
  int evaluation = 0;
  bool improved = false;
};

// A polynomial surrogate in the coded active parameters u (A = u[0], B = u[1], ... in
// fitting.active order). It predicts ln(target), except strength_distance, predicted directly.
struct SurrogateTermView {
  std::string label;        // "1", "A", "AB", "A^2"
  std::vector<int> powers;  // per active parameter
  double coef = 0;
};

struct SurrogateView {
  std::string target;
  double r2 = 0, r2_pred = 0;
  int points = 0;
  std::vector<SurrogateTermView> terms;
  double predict(const std::vector<double>& u) const;  // sum of coef * prod u_j^p_j
};

struct HistoryEntry {
  int evaluation = 0;
  std::string stage;
  double objective = 0;             // NaN when the evaluation failed (null in the file)
  std::vector<double> parameters;   // natural values in CampaignView::parameters order (history.csv); empty when not read
};

struct CampaignView {
  std::string source;  // the campaign folder
  std::string name, description;
  // provenance
  std::string dataset, dataset_name, dataset_sha256, spec_file, spec_sha256, spec_text;
  std::string bpmcal_version, seed, templates, date;
  int tests_per_evaluation = 0, evaluations = 0, virtual_tests_simulated = 0, tests_in_store_at_start = 0, ranks = 1;
  std::optional<double> run_time_s;  // wall time of the campaign, when the file records it

  std::vector<CampaignParameter> parameters;
  std::vector<std::pair<std::string, double>> fixed;
  double mass_scale = 1;
  std::vector<std::string> correlation_parameters;
  std::vector<std::vector<double>> correlation;
  std::string correlation_note;
  std::vector<CampaignTarget> targets;
  double objective = 0;
  int best_evaluation = 0;

  bool screening_ran = false;
  std::string screening_design;
  std::vector<ScreeningResponseView> screening;

  bool has_fitting = false, direct_search = false;
  std::string fitting_note;
  std::vector<std::string> active;  // names, in surrogate-letter order
  std::vector<FittingRoundView> rounds;
  std::vector<SurrogateView> surrogates;

  bool refinement_ran = false, covariance = false;
  std::string refinement_summary;
  // The covariance's Jacobian (calibration/calibrate/regression_jacobian.hpp); empty method when
  // the file does not say.
  std::string jacobian_method;
  int jacobian_points = 0;
  double jacobian_radius = std::nan(""), jacobian_scatter = std::nan("");
  double refinement_start = 0, refinement_end = 0;

  // Stage 4 (calibration/calibrate/validation.hpp), absent in older campaigns.
  struct ValidationCandidateView {
    int evaluation = 0;
    std::string stage;
    double plan_objective = 0, validation_objective = 0, pooled_objective = 0;
    bool chosen = false;
    int model = 0;  // index into models
  };
  // The active sets fitted ([screening] models; one unless the spec asks for more).
  struct ModelView {
    std::vector<std::string> active;
    double bootstrap_fraction = 0, best_pooled_objective = 0;
    bool chosen = false;
  };
  std::vector<ModelView> models;
  bool validation_ran = false;
  int validation_tests = 0;
  int tests_behind_targets = 0;  // 0: the plan's tests
  std::vector<ValidationCandidateView> validation;
  // The result as the minimum of the targets' planes (calibration/calibrate/surface_minimum.hpp),
  // absent in older campaigns (surface_present false).
  bool surface_present = false, surface_computed = false, surface_used = false;
  std::string surface_reason;
  int surface_points = 0, surface_candidate = 0;
  double surface_predicted = std::nan(""), surface_pooled = std::nan(""), surface_candidate_pooled = std::nan("");

  std::vector<HistoryEntry> history;
  bool history_has_parameters = false;  // history.csv was read

  const CampaignParameter* parameter(const std::string& name) const;
};

// Coded level c in [-1, 1] to the natural value, and back, by the parameter's scale (log: c is
// linear in ln value).
double natural_of(const CampaignParameter& p, double coded);
double coded_of(const CampaignParameter& p, double natural);

// The objective the calibration minimises, sum of w r^2, predicted by the surrogates at the coded
// active levels u; NaN when a target has no surrogate.
double surrogate_objective(const CampaignView& c, const std::vector<double>& u);

}  // namespace bpmcal::reports
