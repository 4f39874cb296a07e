#pragma once
// Stage 3, refinement and uncertainty (Ceres Solver): Levenberg-Marquardt on the weighted target
// residuals over the active parameters from the best point so far, with the Jacobian by central
// differences of real virtual tests (common random numbers make the differences smooth), and
// the covariance of the parameters from Ceres' Covariance on the standardised residuals
// r / se (se: the measured and simulated targets' sampling errors combined):
//     Cov(u) = (J' J)^-1,   J = d(r / se) / du   (coded units)
// (J: central differences, then, where enough evaluations lie near the result, a plane through
// them: regression_jacobian.hpp), mapped to natural units by the factor coding (log scale: d ln v / du = (ln high - ln low) / 2).
// A parameter is reported not identifiable when the covariance is rank deficient in its
// direction or its standard error exceeds the half-width of its range (the data cannot tell
// its value within the range searched).
#include <string>
#include <vector>

#include "calibration/calibrate/evaluator.hpp"
#include "calibration/calibrate/parameter_ridge.hpp"

namespace bpmcal::calib {

struct RefinementResult {
  bool ran = false;
  std::string summary;              // Ceres' brief report
  int iterations = 0;
  std::vector<double> start, end;   // full coded vectors
  double start_objective = 0.0, end_objective = 0.0;
  bool covariance_ok = false;
  std::vector<int> active;          // free-parameter indices the covariance is over
  std::vector<double> se_coded;     // per active parameter
  std::vector<double> se_natural;   // per active parameter (SI)
  std::vector<std::vector<double>> correlation;  // active x active
  std::vector<bool> identifiable;   // per active parameter
  std::vector<ParameterRidge> ridges;  // correlated pairs (|r| >= 0.9): the combination the data fix; indices into active
  // The covariance's Jacobian: "regression" (regression_jacobian.hpp) or "central differences"
  // (the radius 0, or too few evaluations near the result).
  std::string jacobian = "central differences";
  int jacobian_points = 0;
  double jacobian_radius = 0.0;   // coded
  double jitter = kNaN;           // rms residual of the regression planes, in target standard errors
  std::vector<double> se_natural_central;  // per active parameter: the standard errors central differences alone give
  // The same plane through all the model's evaluations after screening (the surface's points,
  // surface_minimum.hpp): the slopes averaged over where the campaign went. Each standard
  // error reported is the larger of the two; the correlations are the near plane's.
  int region_points = 0;
  std::vector<double> se_natural_near, se_natural_region;  // per active parameter; empty when not computed
  std::string note;
};

// Evaluations the refinement needs at most (for the budget reserve).
int refinement_evaluations(int active, const RefinementOptions& o);

// The Levenberg-Marquardt steps from the best point so far (start, end, summary).
RefinementResult run_refinement(Evaluator& ev, const CalibrationSpec& spec, const std::vector<int>& active);

// The covariance of the active parameters at `point` (the campaign's result, validation.hpp),
// from the plan's rocks: the Jacobian of its standardised residuals by central differences.
// Only after a refinement that ran.
void compute_covariance(Evaluator& ev, const CalibrationSpec& spec, const EvaluationResult& point, RefinementResult& rr);

}  // namespace bpmcal::calib
