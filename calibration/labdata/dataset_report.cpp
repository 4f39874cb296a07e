#include "calibration/labdata/dataset_report.hpp"

#include "calibration/labdata/curve_features.hpp"

#include <cmath>
#include <sstream>

#include "calibration/util/json.hpp"
#include "calibration/util/number_text.hpp"

namespace bpmcal::calib {

namespace {

std::string fx(double v, int d) { return format_fixed(v, d); }

std::string qkey(double p) {
  const int pc = static_cast<int>(std::lround(p * 100));
  return std::string("p") + (pc < 10 ? "0" : "") + std::to_string(pc);
}

using nlohmann::ordered_json;

ordered_json summary_json(const Summary& s, double scale) {
  auto quantiles = ordered_json::object();
  for (const auto& [p, v] : s.quantiles) quantiles[qkey(p)] = json_value(v * scale);
  return {{"n", json_value(s.n)},
          {"mean", json_value(s.mean * scale)},
          {"sd", json_value(s.sd * scale)},
          {"median", json_value(s.median * scale)},
          {"min", json_value(s.min * scale)},
          {"max", json_value(s.max * scale)},
          {"quantiles", std::move(quantiles)}};
}

ordered_json correlation_json(const Correlation& c) {
  return {{"n", json_value(c.n)}, {"pearson", json_value(c.pearson)}, {"spearman", json_value(c.spearman)}};
}

ordered_json power_json(const PowerLawFit& f) {
  return {{"n", json_value(f.n)},
          {"exponent", json_value(f.exponent)},
          {"exponent_se", json_value(f.exponent_se)},
          {"prefactor", json_value(f.prefactor)},
          {"r_squared", json_value(f.r_squared)}};
}

ordered_json pair_json(double a, double b) { return ordered_json::array({json_value(a), json_value(b)}); }

std::string summary_line(const std::string& name, const Summary& s, double scale, int d, const std::string& unit) {
  std::ostringstream o;
  o << "  " << name << " (" << unit << "): n " << s.n;
  if (s.n > 0)
    o << ", mean " << fx(s.mean * scale, d) << ", sd " << fx(s.sd * scale, d) << ", median " << fx(s.median * scale, d) << ", min "
      << fx(s.min * scale, d) << ", max " << fx(s.max * scale, d);
  o << "\n";
  return o.str();
}

}  // namespace

std::string check_report_text(const Dataset& ds, const DatasetAnalysis& an) {
  std::ostringstream o;
  for (const auto& p : an.problems) o << p.text() << "\n";
  int usable = 0;
  for (const auto& r : an.records) usable += r.usable ? 1 : 0;
  o << ds.info.name << ": " << an.records.size() << " records, " << usable << " usable; " << an.errors << " errors, "
    << an.warnings << " warnings, " << an.notes << " notes\n";
  return o.str();
}

std::string statistics_text(const Dataset& ds, const DatasetStatistics& st) {
  std::ostringstream o;
  o << "Data set " << ds.info.name << (ds.info.synthetic ? " (SYNTHETIC)" : "") << "\n";
  o << "  records " << st.records << ", usable " << st.usable << ", broken " << st.broken << " (single " << st.single
    << ", sequential " << st.sequential << ", ambiguous " << st.ambiguous << "), unbroken (censored) " << st.censored << "\n";
  o << "  problems: " << st.errors << " errors, " << st.warnings << " warnings (see bpmcal data check)\n";
  o << "Hiramatsu-Oka strength of the broken rocks, 2.8 Fc / (pi D^2) (thesis Eq. 19)\n";
  o << "  mean strength " << fx(st.strength_Pa.mean * 1e-6, 2) << " MPa\n";
  o << summary_line("strength", st.strength_Pa, 1e-6, 2, "MPa");
  if (st.strength_Pa.n > 0) {
    o << "  quantiles (MPa):";
    for (const auto& [p, v] : st.strength_Pa.quantiles) o << " " << qkey(p) << " " << fx(v * 1e-6, 2);
    o << "\n";
  }
  o << summary_line("critical force", st.critical_force_N, 1.0, 1, "N");
  o << summary_line("height", st.height_m, 1e3, 2, "mm");
  o << summary_line("mass", st.mass_kg, 1e3, 2, "g");
  o << summary_line("compression at breakage", st.compression_at_break, 100.0, 2, "%");
  o << summary_line("secant stiffness", st.secant_stiffness_N_per_m, 1e-3, 0, "N/mm");
  o << summary_line("work to breakage", st.work_to_break_J, 1.0, 3, "J");
  o << curve_features_text(st.curve_features);
  o << "Size effect (thesis Figures 40-41)\n";
  o << "  Fc vs height: pearson " << fx(st.force_vs_height.pearson, 3) << ", spearman " << fx(st.force_vs_height.spearman, 3)
    << "; Fc = " << fx(st.force_vs_height_fit.prefactor, 3) << " D^" << fx(st.force_vs_height_fit.exponent, 3) << " (+- "
    << fx(st.force_vs_height_fit.exponent_se, 3) << ", N and mm, R2 " << fx(st.force_vs_height_fit.r_squared, 3) << ")\n";
  o << "  Fc vs mass:   pearson " << fx(st.force_vs_mass.pearson, 3) << ", spearman " << fx(st.force_vs_mass.spearman, 3)
    << "; Fc = " << fx(st.force_vs_mass_fit.prefactor, 3) << " m^" << fx(st.force_vs_mass_fit.exponent, 3) << " (+- "
    << fx(st.force_vs_mass_fit.exponent_se, 3) << ", N and g, R2 " << fx(st.force_vs_mass_fit.r_squared, 3) << ")\n";
  o << "  strength vs height: sigma ~ D^" << fx(st.strength_vs_height_fit.exponent, 3) << " (+- "
    << fx(st.strength_vs_height_fit.exponent_se, 3) << ")\n";
  const auto& w = st.weibull;
  o << "Weibull fit (maximum likelihood, " << w.censored << " right-censored)\n";
  if (!w.ok) {
    o << "  not fitted: " << w.message << "\n";
  } else {
    const int pc = static_cast<int>(std::lround(w.confidence * 100));
    o << "  modulus " << fx(w.shape, 3) << " (" << pc << " % CI likelihood ratio " << fx(w.shape_lr_lo, 3) << " - "
      << fx(w.shape_lr_hi, 3) << ", Wald " << fx(w.shape_wald_lo, 3) << " - " << fx(w.shape_wald_hi, 3) << ")\n";
    o << "  scale " << fx(w.scale * 1e-6, 3) << " MPa (" << pc << " % CI likelihood ratio " << fx(w.scale_lr_lo * 1e-6, 3) << " - "
      << fx(w.scale_lr_hi * 1e-6, 3) << ", Wald " << fx(w.scale_wald_lo * 1e-6, 3) << " - " << fx(w.scale_wald_hi * 1e-6, 3)
      << ")\n";
    o << "  fitted mean " << fx(w.mean * 1e-6, 3) << " MPa, median " << fx(w.median * 1e-6, 3) << " MPa\n";
    o << "  goodness of fit (broken rocks): KS D " << fx(st.goodness.ks_D, 4) << " (p " << fx(st.goodness.ks_p, 3)
      << "), AD A2 " << fx(st.goodness.ad_A2, 4) << ", A2* " << fx(st.goodness.ad_A2_star, 4) << " vs 5 % critical "
      << fx(st.goodness.ad_critical_5, 3) << (st.goodness.ad_reject_5 ? " (rejected)" : " (not rejected)") << "\n";
  }
  return o.str();
}

std::string weibull_plot_csv(const DatasetStatistics& st) {
  std::string o = "order,strength_MPa,adjusted_rank,median_rank,ln_strength_MPa,weibull_y,fitted_F,fitted_y\n";
  int i = 0;
  for (const auto& p : st.weibull_plot) {
    o += std::to_string(++i) + ',' + format_number(p.value * 1e-6) + ',' + format_number(p.adjusted_rank) + ',' +
         format_number(p.median_rank) + ',' + format_number(std::log(p.value * 1e-6)) + ',' + format_number(p.y) + ',' +
         format_number(p.fitted_F) + ',' + format_number(p.fitted_y) + '\n';
  }
  return o;
}

namespace {

ordered_json options_json(const AnalysisOptions& options, const DatasetStatistics& st) {
  const DetectionOptions& d = options.detection;
  ordered_json j;
  j["contact_threshold_N"] = json_value(d.contact_threshold_N);
  j["compression_limit"] = json_value(d.compression_limit);
  j["hysteresis_N"] = json_value(d.hysteresis_N);
  j["hysteresis_rel"] = json_value(d.hysteresis_rel);
  j["min_break_drop"] = json_value(d.min_break_drop);
  j["clear_break_drop"] = json_value(d.clear_break_drop);
  j["reloaded_is_chip"] = json_value(d.reloaded_is_chip);
  j["floor_threshold_multiple"] = json_value(d.floor_threshold_multiple);
  j["floor_rel"] = json_value(d.floor_rel);
  j["chip_drop"] = json_value(d.chip_drop);
  j["chip_force_fraction"] = json_value(d.chip_force_fraction);
  j["ambiguous_below"] = json_value(d.ambiguous_below);
  j["displacement_noise_mm"] = json_value(d.displacement_noise_m * 1e3);
  j["height_tolerance_mm"] = json_value(options.height_tolerance_m * 1e3);
  j["height_tolerance_rel"] = json_value(options.height_tolerance_rel);
  j["force_tolerance_rel"] = json_value(options.force_tolerance_rel);
  j["shape_factor_min"] = json_value(options.shape_factor_min);
  j["shape_factor_max"] = json_value(options.shape_factor_max);
  j["weibull_confidence"] = json_value(st.weibull.confidence);
  return j;
}

ordered_json counts_json(const DatasetStatistics& st) {
  return {{"records", json_value(st.records)},       {"usable", json_value(st.usable)},
          {"broken", json_value(st.broken)},         {"censored", json_value(st.censored)},
          {"single", json_value(st.single)},         {"sequential", json_value(st.sequential)},
          {"ambiguous", json_value(st.ambiguous)},   {"errors", json_value(st.errors)},
          {"warnings", json_value(st.warnings)}};
}

ordered_json weibull_json(const DatasetStatistics& st) {
  const auto& w = st.weibull;
  const auto& g = st.goodness;
  ordered_json j;
  j["ok"] = w.ok;
  j["message"] = w.message;
  j["failures"] = json_value(w.failures);
  j["censored"] = json_value(w.censored);
  j["shape"] = json_value(w.shape);
  j["scale_MPa"] = json_value(w.scale * 1e-6);
  j["log_likelihood"] = json_value(w.log_likelihood);
  j["confidence"] = json_value(w.confidence);
  j["shape_se"] = json_value(w.shape_se);
  j["scale_se_MPa"] = json_value(w.scale_se * 1e-6);
  j["shape_ci_wald"] = pair_json(w.shape_wald_lo, w.shape_wald_hi);
  j["shape_ci_lr"] = pair_json(w.shape_lr_lo, w.shape_lr_hi);
  j["scale_ci_wald_MPa"] = pair_json(w.scale_wald_lo * 1e-6, w.scale_wald_hi * 1e-6);
  j["scale_ci_lr_MPa"] = pair_json(w.scale_lr_lo * 1e-6, w.scale_lr_hi * 1e-6);
  j["mean_MPa"] = json_value(w.mean * 1e-6);
  j["median_MPa"] = json_value(w.median * 1e-6);
  j["goodness_of_fit"] = {{"sample", "broken rocks"},
                          {"n", json_value(g.n)},
                          {"ks_D", json_value(g.ks_D)},
                          {"ks_p", json_value(g.ks_p)},
                          {"ad_A2", json_value(g.ad_A2)},
                          {"ad_A2_star", json_value(g.ad_A2_star)},
                          {"ad_critical_5", json_value(g.ad_critical_5)},
                          {"ad_reject_5", json_value(g.ad_reject_5)}};
  return j;
}

ordered_json weibull_plot_json(const DatasetStatistics& st) {
  auto a = ordered_json::array();
  for (const auto& p : st.weibull_plot) {
    a.push_back({{"strength_MPa", json_value(p.value * 1e-6)},
                 {"adjusted_rank", json_value(p.adjusted_rank)},
                 {"median_rank", json_value(p.median_rank)},
                 {"ln_strength_MPa", json_value(std::log(p.value * 1e-6))},
                 {"y", json_value(p.y)},
                 {"fitted_F", json_value(p.fitted_F)},
                 {"fitted_y", json_value(p.fitted_y)}});
  }
  return a;
}

ordered_json record_json(const RecordAnalysis& r) {
  const auto& b = r.breakage;
  ordered_json j;
  j["id"] = r.id;
  j["usable"] = r.usable;
  j["broken"] = r.usable && b.broken;
  j["censored"] = json_value(r.censored);
  j["mode"] = json_value(b.mode);
  j["critical_force_N"] = json_value(b.critical_force_N);
  j["height_mm"] = json_value(r.height_m * 1e3);
  j["height_source"] = json_value(r.height_source);
  j["mass_g"] = json_value(r.mass_kg * 1e3);
  j["strength_MPa"] = json_value(r.strength_Pa * 1e-6);
  j["compression_at_break"] = json_value(b.compression_at_break);
  j["secant_stiffness_N_per_mm"] = json_value(b.secant_stiffness_N_per_m * 1e-3);
  j["work_to_break_J"] = json_value(b.work_to_break_J);
  j["confidence"] = json_value(b.confidence);
  j["ambiguous"] = json_value(b.ambiguous);
  j["precursor_drops"] = json_value(b.precursor_drops);
  j["peak_index"] = static_cast<int>(b.peak_index);
  j["contact_index"] = static_cast<int>(b.contact_index);
  return j;
}

}  // namespace

nlohmann::ordered_json statistics_json(const Dataset& ds, const std::string& source, const AnalysisOptions& options,
                                       const DatasetAnalysis& an, const DatasetStatistics& st) {
  ordered_json j;
  j["format"] = "bpmcal-spb-stats";
  j["format_version"] = 1;
  j["dataset"] = {{"name", ds.info.name},
                  {"source", source},
                  {"synthetic", ds.info.synthetic},
                  {"density_kg_m3", json_value(ds.info.density_kg_m3)},
                  {"contact_threshold_N", json_value(ds.info.contact_threshold_N)},
                  {"compression_limit", json_value(ds.info.compression_limit)}};
  j["options"] = options_json(options, st);
  j["counts"] = counts_json(st);
  j["strength_MPa"] = summary_json(st.strength_Pa, 1e-6);
  j["critical_force_N"] = summary_json(st.critical_force_N, 1.0);
  j["height_mm"] = summary_json(st.height_m, 1e3);
  j["mass_g"] = summary_json(st.mass_kg, 1e3);
  j["compression_at_break"] = summary_json(st.compression_at_break, 1.0);
  j["secant_stiffness_N_per_mm"] = summary_json(st.secant_stiffness_N_per_m, 1e-3);
  j["work_to_break_J"] = summary_json(st.work_to_break_J, 1.0);
  j["correlation"] = {{"force_vs_height", correlation_json(st.force_vs_height)},
                      {"force_vs_mass", correlation_json(st.force_vs_mass)}};
  j["size_effect"] = {{"force_N_vs_height_mm", power_json(st.force_vs_height_fit)},
                      {"force_N_vs_mass_g", power_json(st.force_vs_mass_fit)},
                      {"strength_MPa_vs_height_mm", power_json(st.strength_vs_height_fit)}};
  j["weibull"] = weibull_json(st);
  j["weibull_plot"] = weibull_plot_json(st);
  j["curve_features"] = curve_features_json(st.curve_features);
  auto records = ordered_json::array();
  for (const auto& r : an.records) records.push_back(record_json(r));
  j["records"] = std::move(records);
  auto problems = ordered_json::array();
  for (const auto& p : an.problems) {
    problems.push_back({{"severity", severity_name(p.severity)},
                        {"record", json_value(p.record)},
                        {"where", json_value(p.where)},
                        {"key", json_value(p.key)},
                        {"message", json_value(p.message)}});
  }
  j["problems"] = std::move(problems);
  return j;
}

}  // namespace bpmcal::calib
