#pragma once
// Stage 2, fitting: response surfaces over the active parameters and a trust-region search on
// them (Myers, Montgomery & Anderson-Cook 2016, ch. 6; Conn, Gould & Toint 2000).
//
//  1. A maximin Latin hypercube (doe/latin_hypercube) over the active parameters, the inactive
//     ones at their centre, adds space-filling runs to the screening runs.
//  2. Each round fits, per target, a second-order polynomial in the active coded parameters,
//     plus a main effect of each inactive one (the screening corners hold them at extremes), to
//     the log of the achieved value (the distance as it is), on the evaluated points nearest
//     the trust region's centre, and builds the surrogate objective from the predictions at
//     the inactive parameters' centre.
//  3. NLopt minimises the surrogate inside the trust region: CRS2 with local mutation (Kaelo &
//     Ali 2006, global) then BOBYQA (Powell 2009, local polish). The candidate is verified by
//     real virtual tests (same common random numbers). Progress keeps the region and moves its
//     centre; a round without progress shrinks it.
//     A target whose second-order and linear surfaces both predict worse than fitting.min_r2
//     (leave-one-out R^2) is noise at this scale and enters as its mean ("constant").
//  4. When the targets modelled carry less than 80 % of the weight, the search falls back to
//     BOBYQA directly on the simulations from the best point.
// Stops when the region has shrunk below 0.05 coded units, after max_iterations rounds, or when
// only the refinement's reserve of the budget is left.
#include <string>
#include <vector>

#include "calibration/calibrate/evaluator.hpp"
#include "calibration/calibrate/screening.hpp"

namespace bpmcal::calib {

struct SurrogateModel {
  std::string target;
  std::vector<std::string> terms;   // "1", "A", "AB", "A^2" over the active parameters
  std::vector<std::vector<int>> powers;  // exponent of each active parameter, per term
  std::vector<double> coef;
  double r2 = 0.0, r2_pred = 0.0;
  int points = 0;
  std::string order = "quadratic";  // "linear" or "constant" when the second order predicted badly
};

struct SearchRound {
  int iteration = 0;
  std::string method;               // "surrogate" or "direct"
  std::vector<double> center, candidate;  // full free-parameter coded vectors
  double radius = 0.0;
  double predicted = 0.0;           // surrogate objective at the candidate
  double achieved = 0.0;            // verified objective
  int seq = 0;                      // evaluation of the candidate
  bool improved = false;
};

struct FittingResult {
  std::vector<int> active;          // indices into the free parameters
  std::vector<int> design_seq;      // the Latin hypercube's evaluations
  std::vector<SearchRound> rounds;
  std::vector<SurrogateModel> models;   // of the last round
  bool direct = false;              // fell back to direct search
  std::string note;
};

// reserve: evaluations kept for the refinement stage.
FittingResult run_fitting(Evaluator& ev, const CalibrationSpec& spec, const ScreeningResult& screening, int reserve);

// The surrogate objective of fitted models at active coded point u (used by reports too).
double surrogate_objective(const std::vector<SurrogateModel>& models, const std::vector<TargetWeight>& weights,
                           const std::vector<double>& measured, const std::vector<double>& u);

}  // namespace bpmcal::calib
