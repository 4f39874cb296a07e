#pragma once
// Missing runs of a designed experiment (Yates 1933, "The analysis of replicated experiments when
// the field results are incomplete"; Montgomery 2013, section 4.1.3): a run whose response could
// not be measured gets the value that minimises the residual sum of squares of the model the
// analysis assumes. For a screening that model is the main effects (plus the centre-point
// curvature indicator when centre runs were observed), and the minimiser is that model's
// least-squares prediction from the observed runs: a filled run then has no residual and leaves
// the fit unchanged.
//
// Why not the mean of the observed runs: in a two-level design a run enters every contrast with
// weight +-1/(n/2), so a run filled with the mean instead of its true value d away shifts every
// effect by d/(n/2) and inflates Lenth's PSE by the same amount, hiding real effects.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "doe/design.hpp"

namespace bpmcal::doe {

struct MissingRunFill {
  Eigen::VectorXd y;         // the response with every non-finite entry filled
  std::vector<int> filled;   // rows that were filled
  bool from_model = false;   // false: too few observed runs for the model, filled with their mean
};

// `y` has one entry per design row; NaN or infinite entries are the missing runs. Needs at least
// one observed run; with fewer observed runs than the model has columns plus one (no residual
// degree of freedom), falls back to the observed mean and says so in from_model.
MissingRunFill fill_missing_runs(const Design& d, const Eigen::VectorXd& y);

}  // namespace bpmcal::doe
