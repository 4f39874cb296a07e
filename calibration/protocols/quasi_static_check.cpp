#include "calibration/protocols/quasi_static_check.hpp"

#include <cmath>

namespace bpmcal::calib {

namespace {

QuasiStaticBatch run_at(const BatchPlan& plan, const SpbMaterial& m, const SpbOptions& o, int threads) {
  const BatchResult r = run_batch(plan, m, o, threads);
  QuasiStaticBatch b;
  b.speed_m_s = o.press.speed;
  b.dt_fraction = o.dt_fraction;
  b.tests = static_cast<int>(r.results.size());
  b.wall_seconds = r.wall_seconds;
  for (std::size_t k = 0; k < r.results.size(); ++k) {
    const auto& a = r.analysis.records[k];
    b.mean_critical_force_N += a.breakage.critical_force_N;
    b.mean_strength_Pa += a.strength_Pa;
    b.mean_peak_force_N += r.results[k].press.peak_force_N;
    b.broken += a.breakage.broken ? 1 : 0;
  }
  if (b.tests > 0) {
    b.mean_critical_force_N /= b.tests;
    b.mean_strength_Pa /= b.tests;
    b.mean_peak_force_N /= b.tests;
  }
  return b;
}

}  // namespace

double QuasiStaticCheck::change() const {
  return std::abs(half.mean_critical_force_N - full.mean_critical_force_N) / full.mean_critical_force_N;
}

double QuasiStaticCheck::peak_change() const {
  return std::abs(half.mean_peak_force_N - full.mean_peak_force_N) / full.mean_peak_force_N;
}

namespace {

// The batch as given and again with `halve` applied to a copy of the options.
template <typename Halve>
QuasiStaticCheck run_halved(const BatchPlan& plan, const SpbMaterial& m, const SpbOptions& o, int threads,
                            double tolerance, bool time_step, Halve halve) {
  QuasiStaticCheck c;
  c.tolerance = tolerance;
  c.time_step = time_step;
  c.full = run_at(plan, m, o, threads);
  SpbOptions h = o;
  halve(h);
  c.half = run_at(plan, m, h, threads);
  return c;
}

}  // namespace

QuasiStaticCheck run_quasi_static_check(const BatchPlan& plan, const SpbMaterial& m, const SpbOptions& o,
                                        int threads, double tolerance) {
  return run_halved(plan, m, o, threads, tolerance, false, [](SpbOptions& h) { h.press.speed *= 0.5; });
}

QuasiStaticCheck run_time_step_check(const BatchPlan& plan, const SpbMaterial& m, const SpbOptions& o,
                                     int threads, double tolerance) {
  return run_halved(plan, m, o, threads, tolerance, true, [](SpbOptions& h) { h.dt_fraction *= 0.5; });
}

}  // namespace bpmcal::calib
