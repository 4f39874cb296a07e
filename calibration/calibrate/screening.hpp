#pragma once
// Stage 1, screening (Montgomery 2013, ch. 8): a resolution IV two-level fraction over every
// free parameter (main effects clear of two-factor interactions), or Plackett-Burman above 11
// factors, plus centre points. Each target's response (the logarithm of the achieved value:
// parameters act multiplicatively on strengths and stiffnesses; a distance as it is) is analysed
// by doe/, a run where it could not be computed filled by the main-effects model of the others
// (Yates 1933, doe/missing_runs.hpp: a mean would shift every contrast).
//
// The decision is not Lenth's test. Lenth's pseudo standard error assumes that most effects are
// inert (effect sparsity); over calibration ranges of a decade and more, most of the 15
// contrasts of a 16-run fraction are real, the PSE is inflated, and a parameter that halves the
// compression at breakage (the contact shear modulus) was declared insignificant in one run and
// significant in the next. Instead (Brun, Reichert & Kuensch 2001; doe/subset_selection.hpp):
// each parameter's main effects on the weighted residuals, sqrt(w_t) x effect_tj, form a column
// of a sensitivity matrix, and parameters are chosen by column pivoting while the part of the
// column not explained by those already chosen reaches [screening] min_effect, at most as many as
// there are targets (more could not be determined). A parameter with a large effect that another
// already carries (bond radius next to bond strength: both scale the strength) is fixed: fitting
// both gives a ridge, not values. Lenth's margins stay in the report as a diagnostic.
#include <string>
#include <vector>

#include "calibration/calibrate/evaluator.hpp"
#include "doe/analysis.hpp"

namespace bpmcal::calib {

struct ScreeningResponse {
  std::string name;                 // target name, or "objective"
  doe::AnalysisResult analysis;
  std::vector<double> main_effect;  // per free parameter (effect on the response)
  double margin = 0.0;              // Lenth's ME
  int substituted = 0;              // runs whose target could not be computed (filled: doe/missing_runs.hpp)
  bool substituted_from_model = true;  // false: filled with the observed mean (too few runs for the model)
};

struct ScreeningResult {
  bool ran = false;
  doe::Design design;
  std::string design_label;         // e.g. "2^(7-3) resolution IV, 16 runs + 2 centre points"
  std::vector<int> run_seq;         // evaluation seq of each design row
  std::vector<ScreeningResponse> responses;
  std::vector<bool> active;         // per free parameter
  std::vector<std::string> reason;  // per free parameter: why active or fixed
  std::vector<double> total_effect;  // per free parameter: norm of its effects on the weighted residuals
  std::vector<double> unique_effect; // per free parameter: the part the chosen others do not explain
  // Stability of the decision: the fraction of bootstrap resamples of the rocks in which the
  // same selection chooses each parameter ([screening] bootstrap resamples; empty when 0).
  int bootstrap_resamples = 0;
  std::vector<double> bootstrap_fraction;
  std::vector<std::pair<std::vector<int>, int>> bootstrap_sets;  // active sets chosen, and how often
  // What the calibrated values owe to the fixed parameters (doe::left_out_compensation on the same
  // weighted effects): dependence[a][j], for active a and fixed j (free-parameter indices; zero
  // elsewhere), is how far a moves, coded, per coded unit that j's truth lies from its centre
  // (bond strength against its spread: a wider spread weakens the rock, so a higher strength
  // gives the same targets). Linear model of the screening: a first-order estimate.
  std::vector<std::vector<double>> dependence;
  // The sensitivity matrix of the decision: sqrt(w_t) x main effect, targets x free parameters.
  Eigen::MatrixXd weighted;
  // The models to fit ([screening] models): models[0] is `active`, the others the bootstrap's
  // most frequent other sets; model_fraction[m]: the fraction of resamples that chose each.
  std::vector<std::vector<bool>> models;
  std::vector<double> model_fraction;
};

ScreeningResult run_screening(Evaluator& ev, const CalibrationSpec& spec);

// The screening result as model m would have it: its active set, reasons that say so, the
// unexplained effects and the dependence recomputed for that set. Model 0 is `s` itself.
ScreeningResult screening_for_model(const ScreeningResult& s, std::size_t m, const CalibrationSpec& spec);

// Is the screening's decision a property of the rocks or of the parameters? The runs' rocks are
// resampled with replacement (Efron & Tibshirani 1993), the same resample in every run so that
// the runs stay common-random-number pairs; each resample's targets give main effects (mean at
// +1 minus mean at -1) and the same subset selection. Returns, per factor, the fraction of the
// `resamples` in which it was chosen. A parameter chosen in, say, 20-80 % is a coin flip of the
// plan's rocks: fixing it may bias the others (the twin experiment's failure; docs/validation.md, "Twins"). No
// simulation: the runs' stored outcomes only. Deterministic for a seed.
// With `sets`, also every active set the resamples chose (sorted parameter indices) and how
// many resamples chose it, the most frequent first (ties: the smaller set, then lexicographic).
std::vector<double> screening_bootstrap(const doe::Design& design, const std::vector<EvaluationResult>& runs,
                                        const StrengthSample& measured, const CalibrationSpec& spec, int resamples,
                                        std::uint64_t seed,
                                        std::vector<std::pair<std::vector<int>, int>>* sets = nullptr);

}  // namespace bpmcal::calib
