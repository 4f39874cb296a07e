#include "calibration/calibrate/calibration_targets.hpp"

#include <algorithm>
#include <cmath>

namespace bpmcal::calib {

namespace {

struct TargetInfo {
  TargetKind kind;
  const char* name;
  const char* units;
};
constexpr TargetInfo kTargets[] = {
    {TargetKind::mean_strength, "mean_strength", "Pa"},
    {TargetKind::weibull_modulus, "weibull_modulus", "-"},
    {TargetKind::weibull_scale, "weibull_scale", "Pa"},
    {TargetKind::median_compression, "median_compression", "-"},
    {TargetKind::median_stiffness, "median_stiffness", "N/m"},
    {TargetKind::strength_distance, "strength_distance", "-"},
    {TargetKind::bed_force_curve, "bed_force_curve", "-"},
    {TargetKind::bed_product_curve, "bed_product_curve", "-"},
    {TargetKind::bed_t10, "bed_t10", "%"},
    {TargetKind::compression_distance, "compression_distance", "-"},
    {TargetKind::secant_stiffness, "secant_stiffness", "Pa"},
    {TargetKind::tangent_stiffness, "tangent_stiffness", "Pa"},
    {TargetKind::specific_energy, "specific_energy", "J/kg"},
    {TargetKind::curve_shape, "curve_shape", "-"},
};

double sd_of(const std::vector<double>& v, double mean) {
  if (v.size() < 2) return kNaN;
  double s = 0.0;
  for (double x : v) s += (x - mean) * (x - mean);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

void fill(StrengthSample& s, const std::vector<double>& comp, const std::vector<double>& stiff) {
  std::sort(s.strengths_Pa.begin(), s.strengths_Pa.end());
  s.broken = static_cast<int>(s.strengths_Pa.size());
  s.censored = static_cast<int>(s.censored_Pa.size());
  if (s.broken >= 1) {
    double m = 0.0;
    for (double x : s.strengths_Pa) m += x;
    s.mean_strength = m / s.broken;
    s.sd_strength = sd_of(s.strengths_Pa, s.mean_strength);
  }
  if (s.broken >= 3) s.weibull = fit_weibull(s.strengths_Pa, s.censored_Pa, 0.95, false);  // targets read no intervals
  auto med = [](std::vector<double> v, double& median, double& sd, int& n) {
    n = static_cast<int>(v.size());
    if (v.empty()) return;
    std::sort(v.begin(), v.end());
    median = quantile_sorted(v, 0.5);
    double m = 0.0;
    for (double x : v) m += x;
    sd = sd_of(v, m / static_cast<double>(v.size()));
  };
  med(comp, s.median_compression, s.sd_compression, s.n_compression);
  s.compressions = comp;
  std::sort(s.compressions.begin(), s.compressions.end());
  med(stiff, s.median_stiffness, s.sd_stiffness, s.n_stiffness);
  s.stiffnesses = stiff;
  std::sort(s.stiffnesses.begin(), s.stiffnesses.end());
  s.curve = summarize_curve_features(s.curves);
}

// A curve feature's median as a target, its errors the bootstrap's (curve_features.hpp).
void curve_median(const FeatureStatistic& m, const FeatureStatistic& s, TargetRow& row, double& mse, double& sse) {
  row.measured = m.median;
  row.achieved = s.n >= 3 ? s.median : kNaN;
  mse = m.median_se;
  sse = s.median_se;
}

// The mean where the rocks' values spread over a decade or more with few near the middle: the
// virtual rocks' secant stiffness at a twin's result runs from 1.4e8 to 3e9 Pa (5 to 95 %), and
// medians of 32 of them scatter by +-45 % against +-14 % for their means (29 blocks of 960).
void curve_mean(const FeatureStatistic& m, const FeatureStatistic& s, TargetRow& row, double& mse, double& sse) {
  row.measured = m.mean;
  row.achieved = s.n >= 3 ? s.mean : kNaN;
  mse = m.mean_se;
  sse = s.mean_se;
}

}  // namespace

const char* target_name(TargetKind k) { return kTargets[static_cast<int>(k)].name; }
const char* target_units(TargetKind k) { return kTargets[static_cast<int>(k)].units; }

bool parse_target(const std::string& s, TargetKind& k) {
  for (const auto& t : kTargets)
    if (s == t.name) {
      k = t.kind;
      return true;
    }
  return false;
}

bool target_is_distance(TargetKind k) {
  return k == TargetKind::strength_distance || k == TargetKind::compression_distance || k == TargetKind::bed_force_curve || k == TargetKind::bed_product_curve;
}

bool target_is_bed(TargetKind k) {
  return k == TargetKind::bed_force_curve || k == TargetKind::bed_product_curve || k == TargetKind::bed_t10;
}

std::string target_names() {
  std::string s;
  for (const auto& t : kTargets) s += (s.empty() ? "" : ", ") + std::string(t.name);
  return s;
}

StrengthSample sample_of(const DatasetAnalysis& an) {
  StrengthSample s;
  std::vector<double> comp, stiff;
  for (const auto& r : an.records) {
    if (!r.usable) continue;
    ++s.n;
    if (r.breakage.broken) {
      s.strengths_Pa.push_back(r.strength_Pa);
      if (std::isfinite(r.breakage.compression_at_break)) comp.push_back(r.breakage.compression_at_break);
      if (std::isfinite(r.breakage.secant_stiffness_N_per_m)) stiff.push_back(r.breakage.secant_stiffness_N_per_m);
      s.curves.push_back(r.curve);
    } else if (std::isfinite(r.strength_Pa)) {
      s.censored_Pa.push_back(r.strength_Pa);
    }
  }
  fill(s, comp, stiff);
  return s;
}

StrengthSample sample_of(const std::vector<TestOutcome>& sim) {
  StrengthSample s;
  std::vector<double> comp, stiff;
  for (const auto& o : sim) {
    if (!o.valid) continue;
    ++s.n;
    if (o.broken) {
      s.strengths_Pa.push_back(o.strength_Pa);
      if (std::isfinite(o.compression_at_break)) comp.push_back(o.compression_at_break);
      if (std::isfinite(o.secant_stiffness_N_per_m)) stiff.push_back(o.secant_stiffness_N_per_m);
      s.curves.push_back(o.curve);
    } else if (std::isfinite(o.strength_Pa)) {
      s.censored_Pa.push_back(o.strength_Pa);
    }
  }
  fill(s, comp, stiff);
  return s;
}

double wasserstein1(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.empty() || b.empty()) return kNaN;
  // Merge the breakpoints of both quantile functions (i / na and j / nb) and integrate the
  // piecewise-constant |Qa - Qb|.
  const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
  std::size_t i = 0, j = 0;
  double p = 0.0, w = 0.0;
  while (i < a.size() && j < b.size()) {
    const double pa = static_cast<double>(i + 1) / na, pb = static_cast<double>(j + 1) / nb;
    const double next = std::min(pa, pb);
    w += (next - p) * std::abs(a[i] - b[j]);
    p = next;
    if (pa <= next) ++i;
    if (pb <= next) ++j;
  }
  return w;
}

double median_standard_error(const std::vector<double>& x) {
  const std::size_t n = x.size();
  if (n < 5) return kNaN;
  const double h = 0.98 * std::sqrt(static_cast<double>(n));  // 1.96 / 2 sqrt(n)
  const double mid = 0.5 * static_cast<double>(n);
  // 0-based ranks of the interval's ends, clamped to the sample
  const long lo = std::max(0L, static_cast<long>(std::floor(mid - h)));
  const long hi = std::min(static_cast<long>(n) - 1, static_cast<long>(std::ceil(mid + h)) - 1);
  return (x[static_cast<std::size_t>(hi)] - x[static_cast<std::size_t>(lo)]) / 3.92;
}

TargetEvaluation evaluate_targets(const StrengthSample& m, const StrengthSample& s,
                                  const std::vector<TargetWeight>& weights, const BedAchieved* bed) {
  TargetEvaluation ev;
  ev.objective = 0.0;
  auto se_mean = [](double sd, int n) { return n > 1 && std::isfinite(sd) ? sd / std::sqrt(n) : kNaN; };
  for (const auto& w : weights) {
    TargetRow row{w.kind, w.weight};
    double mse = kNaN, sse = kNaN;  // standard errors of measured and simulated values
    switch (w.kind) {
      case TargetKind::mean_strength:
        row.measured = m.mean_strength;
        row.achieved = s.broken >= 3 ? s.mean_strength : kNaN;
        mse = se_mean(m.sd_strength, m.broken);
        sse = se_mean(s.sd_strength, s.broken);
        break;
      case TargetKind::weibull_modulus:
        row.measured = m.weibull.ok ? m.weibull.shape : kNaN;
        row.achieved = s.weibull.ok ? s.weibull.shape : kNaN;
        mse = m.weibull.shape_se;
        sse = s.weibull.shape_se;
        break;
      case TargetKind::weibull_scale:
        row.measured = m.weibull.ok ? m.weibull.scale : kNaN;
        row.achieved = s.weibull.ok ? s.weibull.scale : kNaN;
        mse = m.weibull.scale_se;
        sse = s.weibull.scale_se;
        break;
      case TargetKind::median_compression:
        row.measured = m.median_compression;
        row.achieved = s.n_compression >= 3 ? s.median_compression : kNaN;
        // Medians' errors from the order statistics: the compressions may fall in two humps
        // (see the header), where normal theory would understate them.
        mse = median_standard_error(m.compressions);
        sse = median_standard_error(s.compressions);
        break;
      case TargetKind::median_stiffness:
        row.measured = m.median_stiffness;
        row.achieved = s.n_stiffness >= 3 ? s.median_stiffness : kNaN;
        mse = median_standard_error(m.stiffnesses);
        sse = median_standard_error(s.stiffnesses);
        break;
      case TargetKind::strength_distance:
        row.measured = 0.0;
        row.achieved = s.broken >= 3 ? wasserstein1(m.strengths_Pa, s.strengths_Pa) / m.mean_strength : kNaN;
        // Sampling error of W1 between two samples of one distribution scales as sd / sqrt(n).
        mse = se_mean(m.sd_strength, m.broken) / m.mean_strength;
        sse = s.broken > 1 ? se_mean(s.sd_strength, s.broken) / m.mean_strength : kNaN;
        break;
      case TargetKind::compression_distance:
        row.measured = 0.0;
        row.achieved = s.n_compression >= 3 && m.median_compression > 0.0
                           ? wasserstein1(m.compressions, s.compressions) / m.median_compression
                           : kNaN;
        mse = se_mean(m.sd_compression, m.n_compression) / m.median_compression;
        sse = s.n_compression > 1 ? se_mean(s.sd_compression, s.n_compression) / m.median_compression : kNaN;
        break;
      // One bed test per evaluation gives no sampling error of its own: se stays NaN and the
      // refinement's standardisation falls back to its fixed 5 % (refinement.cpp).
      case TargetKind::bed_force_curve:
        row.measured = 0.0;
        row.achieved = bed ? bed->force_distance : kNaN;
        break;
      case TargetKind::bed_product_curve:
        row.measured = 0.0;
        row.achieved = bed ? bed->product_distance : kNaN;
        break;
      case TargetKind::bed_t10:
        row.measured = bed ? bed->measured_t10_percent : kNaN;
        row.achieved = bed ? bed->t10_percent : kNaN;
        break;
      case TargetKind::secant_stiffness:
        curve_mean(m.curve.secant_stiffness_Pa, s.curve.secant_stiffness_Pa, row, mse, sse);
        break;
      case TargetKind::tangent_stiffness:
        curve_mean(m.curve.tangent_stiffness_Pa, s.curve.tangent_stiffness_Pa, row, mse, sse);
        break;
      case TargetKind::specific_energy:
        curve_median(m.curve.specific_energy_J_per_kg, s.curve.specific_energy_J_per_kg, row, mse, sse);
        break;
      case TargetKind::curve_shape:
        // The mean, not the median: F / Fc at one compression is bounded and smooth, and its
        // mean moves with every rock where a median would step between them.
        row.measured = m.curve.shape[1].mean;
        row.achieved = s.curve.shape[1].n >= 3 ? s.curve.shape[1].mean : kNaN;
        mse = m.curve.shape[1].mean_se;
        sse = s.curve.shape[1].mean_se;
        break;
    }
    row.measured_se = mse;
    row.achieved_se = sse;
    if (std::isfinite(row.achieved) && std::isfinite(row.measured)) {
      if (target_is_distance(w.kind)) {
        row.residual = row.achieved;
        row.se = std::hypot(mse, sse);
      } else {
        row.residual = (row.achieved - row.measured) / row.measured;
        row.se = std::hypot(mse, sse) / std::abs(row.measured);
      }
      ev.objective += w.weight * row.residual * row.residual;
    } else {
      ev.complete = false;
      ev.objective += w.weight * kFailedResidual * kFailedResidual;
    }
    ev.rows.push_back(row);
  }
  return ev;
}

}  // namespace bpmcal::calib
