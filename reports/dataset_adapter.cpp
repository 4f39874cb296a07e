#include "reports/dataset_adapter.hpp"

#include <cmath>

#include "calibration/labdata/weibull_fit.hpp"

namespace bpmcal::reports {

WeibullCovariance weibull_covariance(const std::vector<double>& failures, const std::vector<double>& censored,
                                     double shape, double scale) {
  // log L as a function of (k, u = ln s).
  auto L = [&](double k, double u) { return calib::weibull_log_likelihood(failures, censored, k, std::exp(u)); };
  const double k = shape, u = std::log(scale);
  const double hk = 1e-4 * k, hu = 1e-4;
  const double l0 = L(k, u);
  const double lkk = (L(k + hk, u) - 2 * l0 + L(k - hk, u)) / (hk * hk);
  const double luu = (L(k, u + hu) - 2 * l0 + L(k, u - hu)) / (hu * hu);
  const double lku = (L(k + hk, u + hu) - L(k + hk, u - hu) - L(k - hk, u + hu) + L(k - hk, u - hu)) / (4 * hk * hu);
  // Observed information I = -H; covariance = I^-1 for the 2 x 2 case.
  const double a = -lkk, b = -lku, d = -luu;
  const double det = a * d - b * b;
  WeibullCovariance c;
  if (!(det > 0)) return c;
  c.var_shape = d / det;
  c.var_ln_scale = a / det;
  c.cov = -b / det;
  return c;
}

DatasetKind dataset_kind(const calib::DatasetInfo& info) {
  if (!info.synthetic) return DatasetKind::lab;
  for (const auto& [key, text] : info.generator) {
    if (key == "command" && text.rfind("bpmcal data synth", 0) == 0) return DatasetKind::reconstruction;
  }
  // calibration/protocols/spb_batch.cpp writes "bpmcal VERSION virtual SPB test" (bpmcal spb and
  // the calibration's best/); `bpmcal spb` may append the material it ran.
  if (info.provenance.find("virtual SPB test") != std::string::npos) return DatasetKind::virtual_tests;
  return DatasetKind::synthetic;
}

DatasetView dataset_view(const calib::Dataset& ds, const calib::DatasetAnalysis& an,
                         const calib::DatasetStatistics& st, const std::string& source) {
  DatasetView v;
  const calib::DatasetInfo& info = ds.info;
  v.name = info.name.empty() ? source : info.name;
  v.description = info.description;
  v.rock = info.rock;
  v.source = source;
  v.kind = dataset_kind(info);
  v.provenance = info.provenance;
  v.rig = info.rig;
  for (const auto& [key, text] : info.generator) {
    if (key == "command") v.generator_command = text;
    if (key == "plate_programme") v.plate_programme = text;
  }
  v.density_kg_m3 = info.density_kg_m3;
  v.contact_threshold_N = info.contact_threshold_N;
  v.compression_limit = info.compression_limit;

  std::vector<double> failures_MPa, censored_MPa;
  for (std::size_t i = 0; i < an.records.size() && i < ds.records.size(); ++i) {
    const calib::RecordAnalysis& a = an.records[i];
    const calib::SpbRecord& r = ds.records[i];
    if (!a.usable) continue;  // errors: left out of the statistics, listed among the findings
    const calib::BreakageResult& b = a.breakage;
    SpecimenView s;
    s.id = a.id;
    s.height_mm = a.height_m * 1e3;
    s.mass_g = a.mass_kg * 1e3;
    s.critical_force_N = b.critical_force_N;
    s.broken = !a.censored && b.broken;
    s.strength_MPa = s.broken ? a.strength_Pa * 1e-6 : std::nan("");
    s.sequential = b.mode == "sequential";
    s.ambiguous = b.ambiguous;
    v.specimens.push_back(s);
    if (std::isfinite(a.strength_Pa)) (s.broken ? failures_MPa : censored_MPa).push_back(a.strength_Pa * 1e-6);

    CurveView c;
    c.id = a.id;
    const double d0 = b.contact ? r.displacement_m[b.contact_index] : 0.0;
    for (std::size_t k = b.contact ? b.contact_index : 0; k < r.size(); ++k) {
      c.displacement_mm.push_back((r.displacement_m[k] - d0) * 1e3);
      c.force_N.push_back(r.force_N[k]);
    }
    if (s.broken && b.peak_index < r.size()) {
      c.peak_displacement_mm = (r.displacement_m[b.peak_index] - d0) * 1e3;
      c.peak_force_N = r.force_N[b.peak_index];
    } else {
      c.peak_displacement_mm = std::nan("");
      c.peak_force_N = b.critical_force_N;
    }
    v.curves.push_back(std::move(c));
  }
  for (const calib::Problem& p : an.problems) {
    v.findings.push_back({calib::severity_name(p.severity), p.record, p.where,
                          p.key.empty() ? p.message : p.key + ": " + p.message});
  }

  const calib::Summary& s = st.strength_Pa;
  if (s.n > 0) {
    v.has_statistics = true;
    v.mean_MPa = s.mean * 1e-6;
    v.sd_MPa = s.sd * 1e-6;
    v.median_MPa = s.median * 1e-6;
    for (const auto& [p, q] : s.quantiles) {
      if (std::abs(p - 0.10) < 1e-9) v.q10_MPa = q * 1e-6;
      if (std::abs(p - 0.90) < 1e-9) v.q90_MPa = q * 1e-6;
    }
  }
  const calib::WeibullFit& w = st.weibull;
  if (w.ok) {
    v.has_weibull = true;
    WeibullView& wv = v.weibull;
    wv.modulus = w.shape;
    wv.scale_MPa = w.scale * 1e-6;
    wv.confidence = w.confidence;
    // Profile-likelihood intervals: better coverage than Wald at n ~ 100 (Lawless 2003, 5.2).
    wv.modulus_lo = w.shape_lr_lo;
    wv.modulus_hi = w.shape_lr_hi;
    wv.scale_lo_MPa = w.scale_lr_lo * 1e-6;
    wv.scale_hi_MPa = w.scale_lr_hi * 1e-6;
    const WeibullCovariance cov = weibull_covariance(failures_MPa, censored_MPa, w.shape, wv.scale_MPa);
    wv.var_m = cov.var_shape;
    wv.var_ln_s0 = cov.var_ln_scale;
    wv.cov_m_ln_s0 = cov.cov;
    wv.ks_statistic = st.goodness.ks_D;
    wv.ks_p = st.goodness.ks_p;
    wv.ad_statistic = st.goodness.ad_A2_star;
    wv.ad_critical_5 = st.goodness.ad_critical_5;
    for (const auto& row : st.weibull_plot) {
      wv.plot_strength_MPa.push_back(row.value * 1e-6);
      wv.plot_F.push_back(row.median_rank);
    }
  }
  auto power = [](const calib::PowerLawFit& f, const char* unit, PowerLawView& out) {
    if (f.n < 3) return false;
    out = {f.prefactor, f.exponent, std::copysign(std::sqrt(std::max(f.r_squared, 0.0)), f.exponent), unit};
    return true;
  };
  v.has_force_vs_height = power(st.force_vs_height_fit, "mm", v.force_vs_height);
  v.has_force_vs_mass = power(st.force_vs_mass_fit, "g", v.force_vs_mass);
  return v;
}

}  // namespace bpmcal::reports
