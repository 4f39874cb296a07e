#include "calibration/labdata/dataset_report.hpp"

#include <cmath>
#include <sstream>

#include "calibration/util/json_writer.hpp"
#include "calibration/util/number_text.hpp"

namespace bpmcal::calib {

namespace {

std::string fx(double v, int d) { return format_fixed(v, d); }

std::string qkey(double p) {
  const int pc = static_cast<int>(std::lround(p * 100));
  return std::string("p") + (pc < 10 ? "0" : "") + std::to_string(pc);
}

void summary_json(JsonWriter& j, const std::string& name, const Summary& s, double scale) {
  j.key(name).begin_object();
  j.member("n", s.n);
  j.member("mean", s.mean * scale).member("sd", s.sd * scale).member("median", s.median * scale);
  j.member("min", s.min * scale).member("max", s.max * scale);
  j.key("quantiles").begin_object();
  for (const auto& [p, v] : s.quantiles) j.member(qkey(p), v * scale);
  j.end_object();
  j.end_object();
}

void correlation_json(JsonWriter& j, const std::string& name, const Correlation& c) {
  j.key(name).begin_object().member("n", c.n).member("pearson", c.pearson).member("spearman", c.spearman).end_object();
}

void power_json(JsonWriter& j, const std::string& name, const PowerLawFit& f) {
  j.key(name).begin_object().member("n", f.n).member("exponent", f.exponent).member("exponent_se", f.exponent_se);
  j.member("prefactor", f.prefactor).member("r_squared", f.r_squared).end_object();
}

void pair_json(JsonWriter& j, const std::string& name, double a, double b) { j.key(name).begin_array().value(a).value(b).end_array(); }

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

std::string statistics_json(const Dataset& ds, const std::string& source, const AnalysisOptions& options,
                            const DatasetAnalysis& an, const DatasetStatistics& st) {
  JsonWriter j;
  j.begin_object();
  j.member("format", "bpmcal-spb-stats").member("format_version", 1);
  j.key("dataset").begin_object();
  j.member("name", ds.info.name).member("source", source).member("synthetic", ds.info.synthetic);
  j.member("density_kg_m3", ds.info.density_kg_m3).member("contact_threshold_N", ds.info.contact_threshold_N);
  j.member("compression_limit", ds.info.compression_limit);
  j.end_object();
  const DetectionOptions& d = options.detection;
  j.key("options").begin_object();
  j.member("contact_threshold_N", d.contact_threshold_N).member("compression_limit", d.compression_limit);
  j.member("hysteresis_N", d.hysteresis_N).member("hysteresis_rel", d.hysteresis_rel);
  j.member("min_break_drop", d.min_break_drop).member("clear_break_drop", d.clear_break_drop);
  j.member("reloaded_is_chip", d.reloaded_is_chip);
  j.member("floor_threshold_multiple", d.floor_threshold_multiple).member("floor_rel", d.floor_rel);
  j.member("chip_drop", d.chip_drop).member("chip_force_fraction", d.chip_force_fraction);
  j.member("ambiguous_below", d.ambiguous_below).member("displacement_noise_mm", d.displacement_noise_m * 1e3);
  j.member("height_tolerance_mm", options.height_tolerance_m * 1e3).member("height_tolerance_rel", options.height_tolerance_rel);
  j.member("force_tolerance_rel", options.force_tolerance_rel);
  j.member("shape_factor_min", options.shape_factor_min).member("shape_factor_max", options.shape_factor_max);
  j.member("weibull_confidence", st.weibull.confidence);
  j.end_object();
  j.key("counts").begin_object();
  j.member("records", st.records).member("usable", st.usable).member("broken", st.broken).member("censored", st.censored);
  j.member("single", st.single).member("sequential", st.sequential).member("ambiguous", st.ambiguous);
  j.member("errors", st.errors).member("warnings", st.warnings);
  j.end_object();
  summary_json(j, "strength_MPa", st.strength_Pa, 1e-6);
  summary_json(j, "critical_force_N", st.critical_force_N, 1.0);
  summary_json(j, "height_mm", st.height_m, 1e3);
  summary_json(j, "mass_g", st.mass_kg, 1e3);
  summary_json(j, "compression_at_break", st.compression_at_break, 1.0);
  summary_json(j, "secant_stiffness_N_per_mm", st.secant_stiffness_N_per_m, 1e-3);
  summary_json(j, "work_to_break_J", st.work_to_break_J, 1.0);
  j.key("correlation").begin_object();
  correlation_json(j, "force_vs_height", st.force_vs_height);
  correlation_json(j, "force_vs_mass", st.force_vs_mass);
  j.end_object();
  j.key("size_effect").begin_object();
  power_json(j, "force_N_vs_height_mm", st.force_vs_height_fit);
  power_json(j, "force_N_vs_mass_g", st.force_vs_mass_fit);
  power_json(j, "strength_MPa_vs_height_mm", st.strength_vs_height_fit);
  j.end_object();
  const auto& w = st.weibull;
  j.key("weibull").begin_object();
  j.member("ok", w.ok).member("message", w.message).member("failures", w.failures).member("censored", w.censored);
  j.member("shape", w.shape).member("scale_MPa", w.scale * 1e-6).member("log_likelihood", w.log_likelihood);
  j.member("confidence", w.confidence).member("shape_se", w.shape_se).member("scale_se_MPa", w.scale_se * 1e-6);
  pair_json(j, "shape_ci_wald", w.shape_wald_lo, w.shape_wald_hi);
  pair_json(j, "shape_ci_lr", w.shape_lr_lo, w.shape_lr_hi);
  pair_json(j, "scale_ci_wald_MPa", w.scale_wald_lo * 1e-6, w.scale_wald_hi * 1e-6);
  pair_json(j, "scale_ci_lr_MPa", w.scale_lr_lo * 1e-6, w.scale_lr_hi * 1e-6);
  j.member("mean_MPa", w.mean * 1e-6).member("median_MPa", w.median * 1e-6);
  j.key("goodness_of_fit").begin_object();
  j.member("sample", "broken rocks").member("n", st.goodness.n).member("ks_D", st.goodness.ks_D).member("ks_p", st.goodness.ks_p);
  j.member("ad_A2", st.goodness.ad_A2).member("ad_A2_star", st.goodness.ad_A2_star);
  j.member("ad_critical_5", st.goodness.ad_critical_5).member("ad_reject_5", st.goodness.ad_reject_5);
  j.end_object();
  j.end_object();
  j.key("weibull_plot").begin_array();
  for (const auto& p : st.weibull_plot) {
    j.begin_object().member("strength_MPa", p.value * 1e-6).member("adjusted_rank", p.adjusted_rank);
    j.member("median_rank", p.median_rank).member("ln_strength_MPa", std::log(p.value * 1e-6)).member("y", p.y);
    j.member("fitted_F", p.fitted_F).member("fitted_y", p.fitted_y).end_object();
  }
  j.end_array();
  j.key("records").begin_array();
  for (const auto& r : an.records) {
    const auto& b = r.breakage;
    j.begin_object().member("id", r.id).member("usable", r.usable).member("broken", r.usable && b.broken);
    j.member("censored", r.censored).member("mode", b.mode).member("critical_force_N", b.critical_force_N);
    j.member("height_mm", r.height_m * 1e3).member("height_source", r.height_source).member("mass_g", r.mass_kg * 1e3);
    j.member("strength_MPa", r.strength_Pa * 1e-6).member("compression_at_break", b.compression_at_break);
    j.member("secant_stiffness_N_per_mm", b.secant_stiffness_N_per_m * 1e-3).member("work_to_break_J", b.work_to_break_J);
    j.member("confidence", b.confidence).member("ambiguous", b.ambiguous).member("precursor_drops", b.precursor_drops);
    j.member("peak_index", static_cast<int>(b.peak_index)).member("contact_index", static_cast<int>(b.contact_index));
    j.end_object();
  }
  j.end_array();
  j.key("problems").begin_array();
  for (const auto& p : an.problems) {
    j.begin_object().member("severity", severity_name(p.severity)).member("record", p.record).member("where", p.where);
    j.member("key", p.key).member("message", p.message).end_object();
  }
  j.end_array();
  j.end_object();
  return j.str();
}

}  // namespace bpmcal::calib
