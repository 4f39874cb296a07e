#pragma once
// The Jacobian of the standardised target residuals at the result, by least squares over the
// campaign's evaluations near it (a first-order response surface: Myers, Montgomery &
// Anderson-Cook 2016, ch. 2 and 6), for the covariance of the calibrated parameters.
//
// Why not central differences alone: common random numbers make every parameter set see the
// same rocks, but a rock's breakage is not a smooth function of the bond parameters. Scaling
// every bond strength by 1.01 changes the critical forces of 64 virtual rocks by 35 % rms (half
// of them by more than 5 %: a split that happened no longer does, or another one does), and
// their mean by +9 % instead of +1 % (docs/calibration.md, "Standard errors"). A difference over a step of 0.08 coded
// units then measures that jitter as much as the slope: for a parameter that moves the targets
// little (the spread of bond strengths, the contact shear modulus) the slope comes out several
// times too large, and its standard error several times too small (a twin's spread 9.5 of its
// own standard errors from the truth). A plane fitted through all evaluations within `radius`
// averages the jitter over many of them; on the central-difference stencil alone it is the
// central differences exactly (the stencil's columns are orthogonal).
//
// The fit is in log(1 + r) for the relative residuals (the targets are closer to linear in the
// logarithm over a few tenths of a coded unit) and in r for the distances, then scaled back to
// dr/du at the centre; every residual is divided by the centre's standard error.
#include <vector>

#include "calibration/calibrate/evaluator.hpp"

namespace bpmcal::calib {

struct RegressionJacobian {
  bool ok = false;
  int points = 0;              // evaluations in the fit
  double radius = 0.0;         // coded units (Euclidean over the active parameters)
  double jitter = kNaN;        // rms residual of the planes, in standard errors of the targets
  std::vector<double> jac;     // targets x active, row-major: d(r / se) / du
};

// Fits over the evaluations of `history` whose targets are all computable, whose parameters
// outside `active` equal the centre's (the same model: the screening corners and other models'
// points hold them elsewhere), and whose active coordinates lie within `radius` of the centre's.
// Needs at least p + 2 such points spanning every active direction; otherwise ok = false.
// `distance[t]`: target t is a distance (its residual is its value, not relative).
RegressionJacobian regression_jacobian(const std::vector<EvaluationResult>& history, const EvaluationResult& center,
                                       const std::vector<int>& active, const std::vector<bool>& distance,
                                       double radius);

// The covariance `near` (p x p, row-major) with each variance raised to `region`'s where that is
// larger, its correlations kept: D R D with D the larger standard errors and R near's
// correlations (positive semi-definite whenever near is). The covariance's two planes, the one
// near the result and the one through all the model's evaluations (refinement.cpp), each miss
// what the other sees; a standard error is a claim, and the larger one is made.
std::vector<double> with_larger_variances(const std::vector<double>& near, const std::vector<double>& region, int p);

}  // namespace bpmcal::calib
