#pragma once
// Stage 1, screening (Montgomery 2013, ch. 8; Lenth 1989): a resolution IV two-level fraction
// over every free parameter (main effects clear of two-factor interactions), or Plackett-Burman
// above 11 factors, plus centre points. Each target's response (the logarithm of the achieved
// value: parameters act multiplicatively on strengths and stiffnesses) is analysed by doe/;
// a parameter is active when its main effect exceeds Lenth's margin of error on any target or
// on the objective. The others are fixed at their centre (the report says why: their largest
// standardised effect and the margin it did not reach).
#include <string>
#include <vector>

#include "calibration/calibrate/evaluator.hpp"
#include "doe/analysis.hpp"

namespace bpmcal::calib {

struct ScreeningResponse {
  std::string name;                 // target name, or "objective"
  doe::AnalysisResult analysis;
  std::vector<double> main_effect;  // per free parameter (effect on the response)
  double margin = 0.0;              // Lenth's ME
  int substituted = 0;              // runs whose target could not be computed (set to the mean)
};

struct ScreeningResult {
  bool ran = false;
  doe::Design design;
  std::string design_label;         // e.g. "2^(7-3) resolution IV, 16 runs + 2 centre points"
  std::vector<int> run_seq;         // evaluation seq of each design row
  std::vector<ScreeningResponse> responses;
  std::vector<bool> active;         // per free parameter
  std::vector<std::string> reason;  // per free parameter: why active or fixed
};

ScreeningResult run_screening(Evaluator& ev, const CalibrationSpec& spec);

}  // namespace bpmcal::calib
