#include "calibration/bed/bed_target.hpp"

namespace bpmcal::calib {

double t10_at_energy(const std::vector<BedEnergyPoint>& c, double e, bool* reached) {
  if (reached) *reached = !c.empty() && c.back().specific_energy_J_kg >= e;
  if (c.empty()) return 0.0;
  if (e <= c.front().specific_energy_J_kg) return c.front().t10_percent;
  for (std::size_t k = 1; k < c.size(); ++k) {
    const BedEnergyPoint& a = c[k - 1];
    const BedEnergyPoint& b = c[k];
    if (e <= b.specific_energy_J_kg) {
      const double span = b.specific_energy_J_kg - a.specific_energy_J_kg;
      if (!(span > 0.0)) return b.t10_percent;
      return a.t10_percent + (e - a.specific_energy_J_kg) / span * (b.t10_percent - a.t10_percent);
    }
  }
  return c.back().t10_percent;
}

BedTargetResult run_bed_target(const SpbMaterial& m, const BedTargetSetup& setup, double energy_J_kg) {
  BedTargetResult out;
  BedOptions o = setup.options;
  if (!setup.sieves_m.empty()) o.product_sieves_m = setup.sieves_m;
  out.run = run_bed_test(setup.templates, m, setup.geometry, setup.feed, o);
  out.ok = out.run.ok;
  out.message = out.run.stop_reason;
  for (const BedSample& s : out.run.samples) {
    out.strain.push_back(s.strain);
    out.force_N.push_back(s.force_N);
    out.pressure_Pa.push_back(s.pressure_Pa);
  }
  out.sieve_m = out.run.product.sieve_m;
  out.passing_percent = out.run.product.passing_percent();
  out.energy_J_kg = energy_J_kg;
  out.t10_at_energy = t10_at_energy(out.run.t10_curve, energy_J_kg, &out.energy_reached);
  out.t10_final = out.run.t10_percent;
  out.specific_energy_J_kg = out.run.specific_energy_J_kg;
  return out;
}

}  // namespace bpmcal::calib
