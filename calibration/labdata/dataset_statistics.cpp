#include "calibration/labdata/dataset_statistics.hpp"

#include <cmath>

namespace bpmcal::calib {

DatasetStatistics dataset_statistics(const DatasetAnalysis& an, double confidence) {
  DatasetStatistics st;
  st.records = static_cast<int>(an.records.size());
  st.errors = an.errors;
  st.warnings = an.warnings;
  std::vector<double> strength, force, height, mass, comp, stiff, work, fails, cens;
  std::vector<double> fh_f, fh_h, fm_f, fm_m, sh_s, sh_h;
  for (const auto& r : an.records) {
    if (!r.usable) continue;
    ++st.usable;
    height.push_back(r.height_m);
    if (!std::isnan(r.mass_kg)) mass.push_back(r.mass_kg);
    const auto& b = r.breakage;
    if (r.censored) {
      ++st.censored;
      cens.push_back(r.strength_Pa);
      continue;
    }
    ++st.broken;
    if (b.mode == "sequential") ++st.sequential;
    else ++st.single;
    if (b.ambiguous) ++st.ambiguous;
    strength.push_back(r.strength_Pa);
    fails.push_back(r.strength_Pa);
    force.push_back(b.critical_force_N);
    if (!std::isnan(b.compression_at_break)) comp.push_back(b.compression_at_break);
    if (!std::isnan(b.secant_stiffness_N_per_m)) stiff.push_back(b.secant_stiffness_N_per_m);
    if (!std::isnan(b.work_to_break_J)) work.push_back(b.work_to_break_J);
    fh_f.push_back(b.critical_force_N);
    fh_h.push_back(r.height_m * 1e3);
    sh_s.push_back(r.strength_Pa * 1e-6);
    sh_h.push_back(r.height_m * 1e3);
    if (!std::isnan(r.mass_kg)) {
      fm_f.push_back(b.critical_force_N);
      fm_m.push_back(r.mass_kg * 1e3);
    }
  }
  st.strength_Pa = summarize(strength);
  st.critical_force_N = summarize(force);
  st.height_m = summarize(height);
  st.mass_kg = summarize(mass);
  st.compression_at_break = summarize(comp);
  st.secant_stiffness_N_per_m = summarize(stiff);
  st.work_to_break_J = summarize(work);
  st.force_vs_height = correlate(fh_h, fh_f);
  st.force_vs_mass = correlate(fm_m, fm_f);
  st.force_vs_height_fit = fit_power_law(fh_h, fh_f);
  st.force_vs_mass_fit = fit_power_law(fm_m, fm_f);
  st.strength_vs_height_fit = fit_power_law(sh_h, sh_s);
  std::vector<CurveFeatures> curves;
  for (const auto& r : an.records)
    if (r.usable && !r.censored) curves.push_back(r.curve);
  st.curve_features = summarize_curve_features(curves);
  st.weibull = fit_weibull(fails, cens, confidence);
  if (st.weibull.ok) {
    st.goodness = goodness_of_fit(fails, st.weibull.shape, st.weibull.scale);
    st.weibull_plot = weibull_plot(fails, cens, st.weibull.shape, st.weibull.scale);
  }
  return st;
}

}  // namespace bpmcal::calib
