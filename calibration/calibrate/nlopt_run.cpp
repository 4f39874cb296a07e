#include "calibration/calibrate/nlopt_run.hpp"

#include <stdexcept>

namespace bpmcal::calib {

NloptEnd optimize_keeping_best(nlopt::opt& o, std::vector<double>& x, double& f) {
  try {
    o.optimize(x, f);
    return NloptEnd::finished;
  } catch (const nlopt::roundoff_limited&) {
    return NloptEnd::roundoff_limited;
  } catch (const nlopt::forced_stop&) {
    return NloptEnd::forced_stop;
  } catch (const std::invalid_argument&) {
    throw;  // a programmer's error: never hidden
  } catch (const std::runtime_error&) {
    // NLOPT_FAILURE: x and f still hold the best point evaluated; the caller compares it with
    // what it had, so a failed search changes nothing.
    return NloptEnd::failure;
  }
}

}  // namespace bpmcal::calib
