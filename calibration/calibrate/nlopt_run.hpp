#pragma once
// One way to run an NLopt optimiser inside the calibration. NLopt's C++ interface reports some
// ends of a search as exceptions although they leave the best point found in x and f (NLopt
// reference, "Error codes", and nlopt.hpp): roundoff_limited (the objective's noise stopped it:
// the point is as good as the noise allows), forced_stop (a callback asked to stop) and a
// generic failure (std::runtime_error). Those are outcomes a search over noisy simulations
// meets in normal use, returned here as a value. invalid_argument (bounds or dimensions wrong:
// a programmer's error) and bad_alloc are not caught.
#include <nlopt.hpp>
#include <vector>

namespace bpmcal::calib {

enum class NloptEnd { finished, roundoff_limited, forced_stop, failure };

// Runs o.optimize(x, f): x holds the start on entry and the best point on return, f its value.
NloptEnd optimize_keeping_best(nlopt::opt& o, std::vector<double>& x, double& f);

}  // namespace bpmcal::calib
