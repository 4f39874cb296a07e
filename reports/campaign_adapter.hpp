#pragma once
// Reads the output folder of `bpmcal calibrate` into a CampaignView: calibration.json (required,
// through calib::read_calibration_json, the code that wrote it)
// and history.csv (optional: the parameter values of every evaluation). Throws InputError
// ("calibration.json:LINE: parameters[2].value: expected a number, found a string") for a
// missing file, bad JSON, or a key missing or of the wrong type.
#include <filesystem>

#include "reports/campaign_view.hpp"

namespace bpmcal::reports {

CampaignView read_campaign(const std::filesystem::path& folder);

}  // namespace bpmcal::reports
