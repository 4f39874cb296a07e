#pragma once
// The result of the campaign as the minimum of a first-order response surface through the
// chosen model's evaluations, not the best single evaluation (issue 6; Myers, Montgomery &
// Anderson-Cook 2016, ch. 2 and 6, for first-order surfaces fitted by least squares).
//
// Why. A virtual rock's breakage jumps with the bond parameters (every strength x 1.01 moves
// 64 rocks' critical forces by 35 % rms), so one evaluation's objective is the smooth
// objective plus a jitter that common random numbers do not remove. The lowest of ~50 such
// objectives is then the luckiest draw, and where the targets barely tell two parameters
// apart (a ridge) it falls where the campaign evaluated most: near the centre of the range,
// where the screening's centre points, the trust region's start and the refinement's
// stencils sit. On twins with 464 lab rocks and the spread of bond strengths free, the best
// draw (even chosen on 64 pooled rocks, stage 4) put `sigma_c` 18-22 % low in 3 runs of 5,
// and the truth, run on the same rocks, scored 0.0012 against the result's 0.0005. A plane
// through all of the model's evaluations averages the jitter over 25-80 of them; its minimum
// put `sigma_c` within 8 % in 11 twins of 13 where the best draw missed by up to 22 %
// (docs/calibration.md, "Surface minimum"; `tests/bench/surface_estimate.py`).
//
// What. Over the evaluations of the model (inactive parameters at the start's values, every
// target computable, not screening corners or centre points: those were chosen before the
// model was), each relative target's log(1 + r) = log(achieved / measured) is fitted as a plane
// in the active coded parameters. The surface's objective is the spec's weighted sum of the
// planes' (exp(plane) - 1)^2, plus `tie_break` |u - u0|^2 with u0 the start: along a ridge
// the planes are level, and the tie-break keeps the start's position on it rather than
// running to a range end (a plane has no minimum along a level direction). The minimum over
// the coded box [-1, 1]^p: the best point of a grid, then NLopt BOBYQA from it.
//
// The planes are straight over the whole model, the targets are not: on the ctest twin (range
// of a decade in two stiffnesses) the planes predicted 9e-7 at their minimum, which scored 0.10
// on its rocks against the stage-4 candidate's 0.005. So the driver runs the minimum on both
// plans and keeps it only if its pooled objective is at most the candidate's plus
// kSurfaceMarginChi2 x `scatter_objective`; else the candidate stays the result, with the
// reason. The candidate's pooled objective is the lowest of several on those rocks, so biased
// low. A point the planes fit exactly has residuals with the planes' scatter s_t, so its
// objective sum w_t s_t^2 chi^2_1 (one target dominating), whose 95 % point is 3.84 times
// sum w s^2. A margin of one sum w s^2 refused a point 2 % / -6 % / +5 % from a twin's truth
// (objective 0.014 against the candidate's 0.0005 and a margin of 0.012; the truth itself
// scored 0.0012 and 0.014 lies within the jitter's reach).
//
// The planes are not extrapolated: the minimum is sought within the span of the model's
// evaluations in each active parameter (the coded box where that span reaches a range end). A
// minimum on a face of that span inside the range, where the start is not, is refused
// (ok = false, `edge_parameter`): a plane has no minimum along a direction the targets barely
// tilt, and there it runs to wherever the points end. On the default twin with lab seed 4243
// the unbounded minimum put the radius multiplier at the top of its range (the evaluations
// reach 0.87 coded) and `sigma_c` 51 % low (the stage-4 candidate: 0 % and -20 %). A minimum
// at a range end that evaluations reach is kept: there the range, not the planes, stops it
// (twin 4242 at 192 rocks per set: the spread at the top of its range, 0.5 against a truth of
// 0.477).
//
// Distances (strength_distance, the bed curves) are left out of the surface: a distance's
// minimum is a V, not a plane. When the relative targets carry less than `min_weight_fraction`
// of the weight, the surface is not used (ok = false, with the reason).
#include <string>
#include <vector>

#include "calibration/calibrate/evaluator.hpp"
#include "calibration/calibrate/validation.hpp"

namespace bpmcal::calib {

// The 95 % point of chi^2 with one degree of freedom (the driver's margin, above).
inline constexpr double kSurfaceMarginChi2 = 3.841;

struct SurfaceMinimumOptions {
  double tie_break = 1e-4;           // objective per coded unit squared away from the start
  double min_weight_fraction = 0.8;  // of the targets' weight on relative targets
  int min_points_per_coefficient = 2;  // points needed: this x (p + 1)
};

struct SurfaceMinimum {
  bool ok = false;
  std::string reason;                // why not used, when !ok
  int points = 0;                    // evaluations in the fit
  std::vector<double> coded;         // all free parameters: the start's, active ones moved
  double predicted_objective = kNaN; // of the planes at the minimum (relative targets only)
  double start_predicted_objective = kNaN;  // of the planes at the start
  double scatter = kNaN;             // rms residual of the planes in log(achieved / measured)
  // sum_t w_t s_t^2 with s_t the rms residual of target t's plane: the objective that a point
  // the planes fit exactly scores from the scatter alone (the driver's margin, see below).
  double scatter_objective = kNaN;
  std::vector<double> predicted_residual;  // per target at the minimum; NaN for distances
  int edge_parameter = -1;           // refused: the free parameter whose evaluations' edge stopped it
  std::vector<double> low, high;     // the span searched, per active parameter (coded)
};

// `history`: the campaign's evaluations; `start`: the stage-4 choice (its inactive parameters
// define the model, its active ones the tie-break's anchor); `active`: indices of the active
// parameters; `weights[t]` and `distance[t]` per target row.
SurfaceMinimum surface_minimum(const std::vector<EvaluationResult>& history, const EvaluationResult& start,
                               const std::vector<int>& active, const std::vector<double>& weights,
                               const std::vector<bool>& distance, const SurfaceMinimumOptions& options = {});

// The campaign's result (the driver's step after stage 4): the surface's minimum of the model
// `active` (free-parameter flags), run on both plans and kept unless refused as above, else
// the stage-4 candidate. `reason` in `surface` names the refusal, with the parameter's name.
struct SurfaceChoice {
  SurfaceMinimum surface;
  bool used = false;
  double pooled_objective = kNaN;   // of the minimum on both plans, when it was run
  EvaluationResult result;          // pooled outcomes and targets
};
SurfaceChoice choose_by_surface(Evaluator& ev, const CalibrationSpec& spec, const ValidationResult& validation,
                                const std::vector<bool>& active);

}  // namespace bpmcal::calib
