#pragma once
// What a report shows of a calibration campaign: the calibration's own result type
// (calibration/calibrate/calibration_result.hpp), read from calibration.json by the code that
// wrote it, and the folder it came from. Values stay in SI (Pa, N/m3, ...); the campaign section
// picks display units.
#include <string>
#include <vector>

#include "calibration/calibrate/calibration_result.hpp"

namespace bpmcal::reports {

struct CampaignView : calib::CalibrationResult {
  std::string source;  // the campaign folder
};

using CampaignParameter = calib::ParameterResult;
using CampaignTarget = calib::TargetResult;
using HistoryEntry = calib::HistoryEntry;
using SurrogateView = calib::SurrogateSummary;

// Targets whose value is a distance (zero at a perfect fit): the residual is the value itself and
// the surrogate models it directly.
inline bool is_distance_target(const CampaignTarget& t) { return calib::target_is_distance(t.kind); }
inline bool is_distance_target(const std::string& target_name) {
  calib::TargetKind k{};
  return calib::parse_target(target_name, k) && calib::target_is_distance(k);
}

// Coded level c in [-1, 1] to the natural value, and back, by the parameter's scale (log: c is
// linear in ln value).
double natural_of(const CampaignParameter& p, double coded);
double coded_of(const CampaignParameter& p, double natural);

// The objective the calibration minimises, sum of w r^2, predicted by the surrogates at the coded
// active levels u; NaN when a target has no surrogate.
double surrogate_objective(const CampaignView& c, const std::vector<double>& u);

}  // namespace bpmcal::reports
