#include "calibration/calibrate/calibration_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "calibration/util/number_text.hpp"

namespace bpmcal::calib {

namespace {

std::string num(double v) { return std::isfinite(v) ? format_number(v) : std::string("nan"); }
std::string fmt4(double v) { return format_significant(v, 4); }

// Display scale of a target value: MPa for strengths, % for the compression ratio.
struct Shown {
  double factor;
  const char* unit;
};
Shown shown(TargetKind k) {
  switch (k) {
    case TargetKind::mean_strength:
    case TargetKind::weibull_scale: return {1e-6, "MPa"};
    case TargetKind::median_compression: return {100.0, "%"};
    case TargetKind::median_stiffness: return {1e-3, "N/mm"};
    case TargetKind::strength_distance:
    case TargetKind::compression_distance: return {1.0, "-"};
    case TargetKind::weibull_modulus: return {1.0, "-"};
    case TargetKind::bed_force_curve:
    case TargetKind::bed_product_curve: return {1.0, "-"};
    case TargetKind::bed_t10: return {1.0, "%"};
    case TargetKind::secant_stiffness:
    case TargetKind::tangent_stiffness: return {1e-6, "MPa"};
    case TargetKind::specific_energy: return {1.0, "J/kg"};
    case TargetKind::curve_shape: return {1.0, "-"};
  }
  return {1.0, ""};
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

void print_headline(const CalibrationResult& r, std::ostream& out) {
  const CalibrationProvenance& p = r.provenance;
  const ValidationSummary& v = r.validation;
  const SurfaceSummary& s = v.surface;
  out << "\nCalibrated " << r.name << " in " << duration_text(p.run_time_s.value_or(std::nan(""))) << " ("
      << r.history.size() << " evaluations, " << p.virtual_tests_simulated << " virtual tests"
      << (r.bed ? " and " + std::to_string(p.bed_tests_simulated) + " bed tests" : std::string()) << " simulated"
      << (p.virtual_tests_simulated < static_cast<int>(r.history.size()) * p.tests_per_evaluation ? ", the rest from the store" : "")
      << "); best: evaluation " << r.best_evaluation << " (" << r.best_stage << "), objective " << fmt4(r.objective);
  if (s.used)
    out << " on " << r.tests_behind_targets << " rocks (the plan's and " << v.tests_per_candidate
        << " others, validation seed " << p.validation_seed << "), achieved targets of both:\n  the minimum of the targets' planes"
        << " through " << s.points << " evaluations of the model (predicted objective " << fmt4(s.predicted_objective)
        << ", scatter " << fmt4(s.scatter_log) << " in log(achieved / measured)), not the best single evaluation: evaluation "
        << s.candidate_evaluation << ", the best of " << v.candidates.size() << " candidates on the pooled rocks, "
        << fmt4(s.candidate_pooled_objective);
  else if (v.ran)
    out << " on " << r.tests_behind_targets << " rocks: the best of " << v.candidates.size() << " candidates re-run on "
        << v.tests_per_candidate << " other rocks (validation seed " << p.validation_seed << "), achieved targets of both"
        << (s.enabled ? ";\n  not the minimum of the targets' planes: " + s.reason : std::string());
  out << "\n";
  if (v.models.size() > 1) {
    // Model selection on the pooled rocks: the active sets fitted and the best of each.
    out << "  models fitted (active sets of the screening's bootstrap; the result is the best on the pooled rocks):\n";
    for (std::size_t m = 0; m < v.models.size(); ++m) {
      const ModelSummary& ms = v.models[m];
      char line[320];
      std::snprintf(line, sizeof line, "    {%s}: %s of resamples, best pooled objective %s%s\n", joined(ms.active).c_str(),
                    (fmt4(100.0 * ms.bootstrap_fraction) + " %").c_str(), fmt4(ms.best_pooled_objective).c_str(),
                    ms.chosen ? "  <- chosen" : m == 0 ? "  (the screening's choice)" : "");
      out << line;
    }
  }
  out << "\n";
}

void print_targets(const CalibrationResult& r, std::ostream& out) {
  out << "  target               measured     achieved   error\n";
  for (const auto& t : r.targets) {
    const Shown s = shown(t.kind);
    char line[160];
    if (target_is_distance(t.kind))
      std::snprintf(line, sizeof line, "  %-19s %9s %12.4f %7s  (%s)\n", t.name.c_str(), "0", t.achieved, "",
                    t.kind == TargetKind::strength_distance      ? "W1 / measured mean"
                    : t.kind == TargetKind::compression_distance ? "W1 / measured median"
                    : t.kind == TargetKind::bed_force_curve      ? "RMS relative force at fixed strains"
                                                                 : "RMS passing fraction at the lab sieves");
    else
      std::snprintf(line, sizeof line, "  %-19s %9.3f %12.3f %+6.1f %%  %s\n", t.name.c_str(), t.measured * s.factor,
                    t.achieved * s.factor, 100.0 * t.residual, s.unit);
    out << line;
  }
}

// "fixed ranges": the spread the fixed parameters' ranges put on an active value.
void print_parameters(const CalibrationResult& r, std::ostream& out) {
  out << "\n  parameter           value           std error  fixed ranges  screening\n";
  for (const auto& p : r.parameters) {
    char line[240], value[64], error[32], ranges[32];
    std::snprintf(value, sizeof value, "%.4g %s", p.value, p.units.c_str());
    std::snprintf(error, sizeof error, std::isfinite(p.standard_error) ? "%.2g" : "-", p.standard_error);
    const double fr = r.screening.ran && p.dependence_known ? p.fixed_range_error : std::nan("");
    std::snprintf(ranges, sizeof ranges, std::isfinite(fr) ? "%.2g" : "-", fr);
    const bool end = p.active && !p.at_range_end.empty();
    std::snprintf(line, sizeof line, "  %-19s %-15s %-10s %-13s %s%s%s%s\n", p.name.c_str(), value, error, ranges,
                  p.active ? "active" : "fixed by screening", end ? ", at the " : "", end ? p.at_range_end.c_str() : "",
                  end ? " end of its range" : "");
    out << line;
  }
  for (const auto& g : r.ridges) {
    char line[320];
    std::snprintf(line, sizeof line,
                  "  ridge: %s and %s (correlation %+.2f): the data fix %s x %s^%.3g = %.4g within %.1f %%, each alone "
                  "only within %.0f %% and %.0f %% (one standard error)\n",
                  g.a.c_str(), g.b.c_str(), g.correlation, g.a.c_str(), g.b.c_str(), g.exponent, g.value,
                  100.0 * g.relative_se, 100.0 * g.relative_se_a, 100.0 * g.relative_se_b);
    out << line;
  }
}

std::string se_list(const std::vector<NamedValue>& v) {
  std::string s;
  for (const auto& nv : v) {
    char b[96];
    std::snprintf(b, sizeof b, "%s%s %.2g", s.empty() ? "" : ", ", nv.name.c_str(), nv.value);
    s += b;
  }
  return s;
}

// Where the standard errors come from (regression_jacobian.hpp), and what central differences
// alone would have said.
void print_standard_error_source(const RefinementSummary& f, std::ostream& out) {
  if (!f.covariance) return;
  if (f.jacobian_method == "regression") {
    const std::string cd = se_list(f.central_standard_errors);
    char line[200];
    std::snprintf(line, sizeof line,
                  "  standard errors: slopes of a plane through %d evaluations within %.2g coded units of the result "
                  "(scatter about it %.2g target standard errors)",
                  f.jacobian_points, f.jacobian_radius, f.jacobian_scatter);
    out << line << "; central differences alone: " << (cd.empty() ? "-" : cd) << "\n";
    if (!f.region_standard_errors.empty())
      out << "    the larger of that plane's (" << se_list(f.near_standard_errors) << ") and the plane's through all "
          << f.region_points << " evaluations of the model after screening (" << se_list(f.region_standard_errors)
          << ") is given: where a ridge bends, the near plane sees only its local direction\n";
  } else if (f.jacobian_radius_requested > 0.0) {
    out << "  standard errors: central differences (" << f.jacobian_points << " evaluations within "
        << fmt4(f.jacobian_radius_requested) << " coded units of the result: too few for a plane)\n";
  }
}

// How much more data each active parameter needs to be known within 10 % (95 %).
void print_rocks_needed(const CalibrationResult& r, std::ostream& out) {
  std::string more;
  for (const auto& name : r.correlation_parameters) {
    const ParameterResult* p = r.parameter(name);
    if (!p || !std::isfinite(p->rocks_factor)) continue;
    const double k = p->rocks_factor;
    char b[96];
    std::snprintf(b, sizeof b, "%s%s %s", more.empty() ? "" : ", ", name.c_str(),
                  k <= 1.0 ? "now" : ("x" + fmt4(std::ceil(k * 10.0) / 10.0)).c_str());
    more += b;
  }
  if (!more.empty())
    out << "  rocks to know each within 10 % (95 %, the fixed ones known; lab and per set alike): " << more << "\n";
}

// What the fixed parameters' centres hold up: where the active values would be with a fixed one
// at either end of its range, where that moves them by 5 % or more.
void print_dependence(const CalibrationResult& r, std::ostream& out) {
  std::ostringstream dep;
  for (const auto& f : r.parameters) {
    if (f.active || !r.screening.ran) continue;
    std::string moved;
    for (const auto& a : r.parameters) {
      if (!a.active || !a.dependence_known) continue;
      const auto d = std::find_if(a.depends_on.begin(), a.depends_on.end(), [&](const ParameterDependence& x) { return x.parameter == f.name; });
      if (d == a.depends_on.end()) continue;
      const double lo = d->at_low, hi = d->at_high, v = a.value;
      if (!(v != 0.0) || !(std::max(std::abs(lo - v), std::abs(hi - v)) >= 0.05 * std::abs(v))) continue;
      char b[160];
      std::snprintf(b, sizeof b, "%s%s %.3g .. %.3g %s (%+.0f %% .. %+.0f %%)", moved.empty() ? "" : ", ", a.name.c_str(), lo,
                    hi, a.units.c_str(), 100.0 * (lo / v - 1.0), 100.0 * (hi / v - 1.0));
      moved += b;
    }
    if (moved.empty()) continue;
    dep << "    " << f.name << " " << fmt4(f.low) << " .. " << fmt4(f.high) << " " << f.units << ": " << moved << "\n";
  }
  if (!dep.str().empty())
    out << "  the active values hold with the fixed ones at their centres; with one at the ends of its range\n"
        << "  they would be (the screening's linear model; calibration.json: depends_on, fixed_range_error):\n"
        << dep.str();
}

// The anchor (posterior_stage.hpp): the batch's offset per target, as a percentage.
void print_anchor(const PosteriorSection& p, std::ostream& out) {
  if (p.anchor_tests <= 0 || p.anchor.empty()) return;
  out << "  batch offset at the result, measured on " << p.anchor_tests << " fresh rocks (the likelihood's shift, +-sd; the batch's own +-sd):";
  for (const auto& a : p.anchor) {
    char item[160];
    if (a.used)
      std::snprintf(item, sizeof item, "\n    %-20s %+.1f +- %.1f %% (batch alone +- %.1f %%)", a.target.c_str(), 100.0 * std::expm1(a.offset),
                    100.0 * a.offset_se, 100.0 * a.prior_se);
    else
      std::snprintf(item, sizeof item, "\n    %-20s not measured (the batch's +- %.1f %% kept)", a.target.c_str(), 100.0 * a.prior_se);
    out << item;
  }
  out << "\n";
}

// The posterior (posterior_stage.hpp): each parameter's median and 95 % interval, the
// combinations the data fix, and the emulators behind them.
void print_posterior(const CalibrationResult& r, std::ostream& out) {
  const PosteriorSection& p = r.posterior;
  if (!p.present) return;
  if (!p.ran) {
    out << "  posterior: not computed: " << p.message << "\n";
    return;
  }
  std::string em;
  for (const auto& e : p.emulators)
    em += (em.empty() ? "" : ", ") + e.target + " " + fmt4(e.predicted_r2) + " (" + std::to_string(e.points) + " points" +
          (e.interior_points > 0 && e.interior_points < e.points
               ? "; " + fmt4(e.interior_predicted_r2) + " on the " + std::to_string(e.interior_points) + " not at a corner"
               : std::string()) +
          (std::isfinite(e.independent_noise_fraction)
               ? "; " + std::to_string(static_cast<int>(std::lround(100.0 * e.independent_noise_fraction))) + " % of the noise independent"
               : std::string()) +
          ")";
  char head[200];
  std::snprintf(head, sizeof head, "%d samples, R-hat %.3g, %d evaluations added where it was uncertain", p.samples, p.max_r_hat,
                p.added_evaluations);
  out << "\n  posterior (uniform prior on the ranges; " << head << "; emulators' predicted R2: " << em << "):\n";
  out << "  parameter           median      95 % interval\n";
  for (const auto& q : p.parameters) {
    char line[240];
    std::snprintf(line, sizeof line, "  %-19s %-11.4g %.3g .. %.3g %s%s\n", q.name.c_str(), q.median, q.lower95, q.upper95,
                  q.units.c_str(),
                  q.not_identified ? "   not identified by these targets (the interval spans most of the range)" : "");
    out << line;
  }
  std::string fixed;
  for (const auto& d : p.directions)
    if (!d.not_identified) fixed += "\n    " + d.text;
  if (!fixed.empty()) out << "  what the data fix (95 %, combinations of ln parameters, best known first):" << fixed << "\n";
  for (const auto& c : p.combinations) {
    out << "  best-known " << c.label << " combination: " << c.text;
    if (std::isfinite(c.lab_floor_half_width95)) {
      char floor[160];
      std::snprintf(floor, sizeof floor, " (the lab's own errors alone: +-%.3g %%; below that only more lab rocks help)",
                    100.0 * c.lab_floor_half_width95);
      out << floor;
    }
    out << "\n";
  }
  if (std::isfinite(p.floor_max_r_hat)) {
    char line[160];
    std::snprintf(line, sizeof line, "  the lab's floors: a second sampler with the emulators exact and no batch term, R-hat %.3g%s\n",
                  p.floor_max_r_hat, p.floor_max_r_hat > 1.1 ? " (> 1.1: read them with care)" : "");
    out << line;
  }
  print_anchor(p, out);
  bool any_unidentified = false;
  for (const auto& q : p.parameters) any_unidentified |= q.not_identified;
  if (any_unidentified)
    out << "  a parameter the targets do not fix needs other knowledge: a bed test, a value measured otherwise, or a target "
           "that sees it (the curves' stiffness and energy, bpmcal data stats)\n";
  if (!p.message.empty()) out << "  note: " << p.message << "\n";
}

// The prediction check (prediction_check.hpp): lab and virtual values with their standard
// errors, the difference with its own, the tolerance and the verdict.
void print_prediction(const PredictionCheck& p, std::ostream& out) {
  if (!p.present) return;
  if (!p.ran) {
    out << "  prediction on unseen rocks: " << p.message << "\n";
    return;
  }
  out << "  prediction on " << p.tests << " unseen rocks (seed " << p.seed << ", " << p.broken << " broken): " << p.verdict
      << "\n  quantity             lab (+-se)            virtual (+-se)        difference (+-se)  tolerance  within  verdict\n";
  for (const auto& c : p.comparisons) {
    const bool strength = c.units == "Pa", compression = c.quantity == "median_compression";
    const double f = strength ? 1e-6 : compression ? 100.0 : 1.0;
    const char* unit = strength ? "MPa" : compression ? "%" : c.units == "-" ? "" : c.units.c_str();
    char lab[48], vir[48], line[256];
    std::snprintf(lab, sizeof lab, "%.4g +- %.2g %s", c.lab * f, c.lab_se * f, unit);
    std::snprintf(vir, sizeof vir, "%.4g +- %.2g %s", c.virtual_value * f, c.virtual_se * f, unit);
    std::string verdict = c.verdict;
    if (c.verdict == "undecided")
      verdict += c.lab_limited ? " (the lab's own error is too large: more lab rocks)"
                 : c.virtual_rocks_to_decide > 0 ? " (" + std::to_string(c.virtual_rocks_to_decide) + " virtual rocks would decide)"
                                                 : "";
    std::snprintf(line, sizeof line, "  %-19s %-21s %-21s %+6.1f +- %4.1f %%   %4.0f %%    %-6s  %s\n", c.quantity.c_str(), lab,
                  vir, 100.0 * c.difference, 100.0 * c.difference_se, 100.0 * c.tolerance, c.within ? "yes" : "no",
                  verdict.c_str());
    out << line;
  }
}

void print_notes(const CalibrationResult& r, std::ostream& out) {
  for (const auto& p : r.parameters)
    if (p.active && !p.at_range_end.empty())
      out << "  note: " << p.name << " ended at the " << p.at_range_end
          << " end of its range: widen the range, or read the value as a bound (its standard error assumes it could move on)\n";
  // A screening decision that a resample of the plan's rocks would often reverse.
  for (const auto& e : r.screening.weighted_effects) {
    const ParameterResult* p = r.parameter(e.parameter);
    const double f = e.bootstrap_fraction;
    if (!p || !(f > 0.2 && f < 0.8)) continue;
    char pct[16];
    std::snprintf(pct, sizeof pct, "%.0f", 100.0 * (p->active ? 1.0 - f : f));
    out << "  note: the result " << (p->active ? "frees " : "fixes ") << p->name << ", yet the screening "
        << (p->active ? "fixes" : "frees") << " it in " << pct << " % of " << r.screening.bootstrap_resamples
        << " bootstrap resamples of the rocks: a decision of these rocks more than of the data;"
        << (p->active ? " its value may trade with another's" : " held at its centre, it may bias the active ones")
        << " (fix it from other knowledge, or run more tests per set)\n";
  }
  char ms[64];
  std::snprintf(ms, sizeof ms, "%.4g", r.mass_scale);
  out << "  mass scale " << ms << " (wave-speed rule; density x this factor)\n";
  if (!r.correlation_note.empty()) out << "  " << r.correlation_note << "\n";
  if (r.bed && !r.bed->energy_reached)
    out << "  note: the best set's bed test ended at " << num(r.bed->simulated_energy_J_kg) << " J/kg, below the lab energy "
        << num(r.bed->energy_J_kg) << " J/kg: bed_t10 is its final t10 (a lower bound)\n";
  if (r.best_mismatches) out << "  WARNING: " << r.best_mismatches << " tests of best/ or best_bed/ differ from the stored outcomes\n";
}

}  // namespace

std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  else std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  return buf;
}

std::string brief_report(const CalibrationResult& r) {
  std::string worst;
  double worst_error = -1.0;
  for (const auto& t : r.targets)
    if (!target_is_distance(t.kind) && std::abs(t.residual) > worst_error) {
      worst_error = std::abs(t.residual);
      worst = t.name;
    }
  std::string s = "bpmcal calibrate " + r.name + ": objective " + fmt4(r.objective) + " at evaluation " +
                  std::to_string(r.best_evaluation) + ", " + std::to_string(r.history.size()) + " evaluations";
  if (!worst.empty()) s += ", largest target error " + fmt4(100.0 * worst_error) + " % (" + worst + ")";
  int active = 0;
  for (const auto& p : r.parameters) active += p.active ? 1 : 0;
  return s + ", " + std::to_string(active) + " of " + std::to_string(r.parameters.size()) + " parameters free";
}

void print_full_report(const CalibrationResult& r, std::ostream& out) {
  print_headline(r, out);
  print_targets(r, out);
  print_parameters(r, out);
  print_standard_error_source(r.refinement, out);
  print_rocks_needed(r, out);
  print_dependence(r, out);
  print_posterior(r, out);
  print_prediction(r.prediction, out);
  print_notes(r, out);
}

}  // namespace bpmcal::calib
