#pragma once
// What a finished calibration prints (Ceres's Summary::BriefReport and FullReport are the model):
// the brief report is one line, the full one the terminal table — targets, parameters with their
// standard errors and screening decisions, ridges, where the standard errors come from, and the
// notes a user must read. Both are printed from the result type alone, so a result read back
// from calibration.json prints the same table as the run that wrote it.
#include <ostream>
#include <string>

#include "calibration/calibrate/calibration_result.hpp"

namespace bpmcal::calib {

std::string brief_report(const CalibrationResult& r);
void print_full_report(const CalibrationResult& r, std::ostream& out);

// "3m05s", "1h02m"; "?" for a negative or non-finite duration (s).
std::string duration_text(double seconds);

}  // namespace bpmcal::calib
