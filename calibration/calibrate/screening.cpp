#include "calibration/calibrate/screening.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "calibration/labdata/number_text.hpp"
#include "doe/design.hpp"
#include "doe/fractional_factorial.hpp"
#include "doe/plackett_burman.hpp"

namespace bpmcal::calib {

namespace {

// Reasons are read by people: four significant digits, not the round-trip text.
std::string short_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// The response a screening analyses for a target: log of the achieved value (the distance is
// used as it is: it is near zero where the fit is good).
double response_value(const TargetRow& r) {
  if (!std::isfinite(r.achieved)) return kNaN;
  if (target_is_distance(r.kind)) return r.achieved;
  return r.achieved > 0.0 ? std::log(r.achieved) : kNaN;
}

}  // namespace

ScreeningResult run_screening(Evaluator& ev, const CalibrationSpec& spec) {
  ScreeningResult s;
  const auto free = spec.free_parameters();
  const int k = static_cast<int>(free.size());
  s.active.assign(static_cast<std::size_t>(k), true);
  s.reason.assign(static_cast<std::size_t>(k), "active: screening off");
  if (!spec.screening.enabled || k < 2) {
    if (k < 2) s.reason.assign(static_cast<std::size_t>(k), "active: the only free parameter");
    return s;
  }
  s.ran = true;
  if (k <= 11) {
    const doe::FractionalChoice c = doe::choose_fractional(k, 0, 4);
    s.design = doe::fractional_factorial(k, c.generators);
    std::ostringstream os;
    os << "2^(" << k << "-" << (k - static_cast<int>(std::log2(c.runs))) << ") resolution "
       << (c.resolution >= 5 ? "V+" : c.resolution == 4 ? "IV" : "III") << " fraction";
    if (!c.generators.empty()) os << " (" << doe::generators_label(c.generators) << ")";
    os << ", " << c.runs << " runs";
    s.design_label = os.str();
  } else {
    s.design = doe::plackett_burman(k);
    s.design_label = "Plackett-Burman, " + std::to_string(s.design.runs()) + " runs";
  }
  doe::add_center_points(s.design, spec.screening.center_points);
  if (spec.screening.center_points > 0)
    s.design_label += " + " + std::to_string(spec.screening.center_points) + " centre points";

  const int n = s.design.runs();
  std::vector<EvaluationResult> runs;
  for (int i = 0; i < n; ++i) {
    std::vector<double> x(static_cast<std::size_t>(k));
    for (int j = 0; j < k; ++j) x[static_cast<std::size_t>(j)] = s.design.coded(i, j);
    runs.push_back(ev.evaluate(x, "screening"));
    s.run_seq.push_back(runs.back().seq);
  }

  // Responses: every weighted target, and the objective (log).
  std::vector<std::pair<std::string, std::vector<double>>> ys;
  for (std::size_t t = 0; t < spec.targets.size(); ++t) {
    std::vector<double> y;
    for (const auto& r : runs) y.push_back(response_value(r.targets.rows[t]));
    ys.emplace_back(target_name(spec.targets[t].kind), y);
  }
  {
    std::vector<double> y;
    for (const auto& r : runs) y.push_back(std::log(std::max(r.objective, 1e-12)));
    ys.emplace_back("objective", y);
  }
  std::vector<double> best_ratio(static_cast<std::size_t>(k), 0.0);
  std::vector<std::string> best_on(static_cast<std::size_t>(k));
  s.active.assign(static_cast<std::size_t>(k), false);
  for (auto& [name, y] : ys) {
    ScreeningResponse resp;
    resp.name = name;
    double sum = 0.0;
    int m = 0;
    for (double v : y)
      if (std::isfinite(v)) sum += v, ++m;
    if (m < n / 2) continue;  // mostly not computable (too few broken rocks): no information
    for (double& v : y)
      if (!std::isfinite(v)) v = sum / m, ++resp.substituted;
    Eigen::VectorXd yv(n);
    for (int i = 0; i < n; ++i) yv(i) = y[static_cast<std::size_t>(i)];
    doe::AnalysisOptions ao;
    ao.alpha = spec.screening.alpha;
    resp.analysis = doe::analyze(s.design, yv, name, ao);
    resp.margin = resp.analysis.lenth ? resp.analysis.lenth->me : 0.0;
    resp.main_effect.assign(static_cast<std::size_t>(k), 0.0);
    for (const auto& e : resp.analysis.effects)
      for (int j = 0; j < k; ++j)
        if (e.term == std::string(1, doe::factor_letter(j)))
          resp.main_effect[static_cast<std::size_t>(j)] = std::isfinite(e.effect) ? e.effect : 2.0 * e.coef;
    for (int j = 0; j < k; ++j) {
      const double ratio = resp.margin > 0 ? std::abs(resp.main_effect[static_cast<std::size_t>(j)]) / resp.margin : 0.0;
      if (ratio > best_ratio[static_cast<std::size_t>(j)]) {
        best_ratio[static_cast<std::size_t>(j)] = ratio;
        best_on[static_cast<std::size_t>(j)] = name;
      }
    }
    s.responses.push_back(std::move(resp));
  }
  // Lenth's pseudo standard error needs enough effects to tell the inert from the active
  // (Lenth 1989 studies m >= 7); a smaller design screens nothing: every factor stays.
  const int effects = s.responses.empty() || !s.responses.front().analysis.lenth ? 0 : s.responses.front().analysis.lenth->m;
  if (effects < 7) {
    for (int j = 0; j < k; ++j) {
      s.active[static_cast<std::size_t>(j)] = true;
      s.reason[static_cast<std::size_t>(j)] = "active: the " + std::to_string(n) + "-run design estimates " +
                                              std::to_string(effects) + " effects, too few for Lenth's method (7+)";
    }
    return s;
  }
  for (int j = 0; j < k; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    s.active[jj] = best_ratio[jj] > 1.0;
    std::ostringstream os;
    if (s.active[jj])
      os << "active: main effect on " << best_on[jj] << " is " << short_number(best_ratio[jj])
         << " x Lenth's margin of error (alpha " << spec.screening.alpha << ")";
    else
      os << "fixed at the centre " << short_number(doe::to_natural(free[jj]->factor, 0.0)) << " "
         << free[jj]->factor.units << ": largest main effect " << short_number(best_ratio[jj])
         << " x Lenth's margin" << (best_on[jj].empty() ? "" : " (on " + best_on[jj] + ")")
         << ", not significant on any target";
    s.reason[jj] = os.str();
  }
  if (std::none_of(s.active.begin(), s.active.end(), [](bool a) { return a; })) {
    const auto j = static_cast<std::size_t>(std::max_element(best_ratio.begin(), best_ratio.end()) - best_ratio.begin());
    s.active[j] = true;
    s.reason[j] = "active: no effect was significant; kept the largest (" + short_number(best_ratio[j]) +
                  " x Lenth's margin on " + best_on[j] + ")";
  }
  return s;
}

}  // namespace bpmcal::calib
