#include "calibration/calibrate/bed_target.hpp"

#include <algorithm>
#include <cmath>

namespace bpmcal::calib {

double t10_at_energy(const std::vector<BedEnergyPoint>& c, double e, bool* reached, bool sieved) {
  if (reached) *reached = !c.empty() && c.back().specific_energy_J_kg >= e;
  if (c.empty()) return 0.0;
  auto t10 = [sieved](const BedEnergyPoint& p) { return sieved ? p.t10_sieved_percent : p.t10_percent; };
  if (e <= c.front().specific_energy_J_kg) return t10(c.front());
  for (std::size_t k = 1; k < c.size(); ++k) {
    const BedEnergyPoint& a = c[k - 1];
    const BedEnergyPoint& b = c[k];
    if (e <= b.specific_energy_J_kg) {
      const double span = b.specific_energy_J_kg - a.specific_energy_J_kg;
      if (!(span > 0.0)) return t10(b);
      return t10(a) + (e - a.specific_energy_J_kg) / span * (t10(b) - t10(a));
    }
  }
  return t10(c.back());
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

namespace bpmcal::calib {

double interpolate_curve(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (x.empty() || !(at >= x.front()) || !(at <= x.back())) return kNaN;
  // First point at or beyond `at`; the curve may dwell (equal x), take the first such point.
  std::size_t k = 0;
  while (k < x.size() && x[k] < at) ++k;
  if (k == 0 || x[k] == at) return y[k];
  const double span = x[k] - x[k - 1];
  return y[k - 1] + (at - x[k - 1]) / span * (y[k] - y[k - 1]);
}

namespace {

// The curve as a function of strain: the running maximum of strain (a piston that backs off by
// noise does not make the curve multivalued), force taken at the first visit of each strain.
void monotone_curve(const std::vector<double>& strain, const std::vector<double>& force, std::vector<double>& xs,
                    std::vector<double>& ys) {
  xs.clear();
  ys.clear();
  for (std::size_t k = 0; k < strain.size(); ++k) {
    if (!std::isfinite(strain[k]) || !std::isfinite(force[k])) continue;
    if (!xs.empty() && strain[k] <= xs.back()) continue;
    xs.push_back(strain[k]);
    ys.push_back(force[k]);
  }
}

}  // namespace

std::string measure_bed_record(const BedRecord& r, const BedRecordSummary& s, const std::vector<double>& strains,
                               double energy_J_kg, BedMeasured& out) {
  out = BedMeasured{};
  out.record = r.id;
  if (r.force_N.empty()) return "record " + r.id + " has no force curve";
  if (!(r.bed_height_m > 0.0)) return "record " + r.id + " has no bed height (index.csv bed_height_mm): no strain";
  std::vector<double> e(r.displacement_m.size());
  for (std::size_t k = 0; k < e.size(); ++k) e[k] = r.displacement_m[k] / r.bed_height_m;
  std::vector<double> xs, ys;
  monotone_curve(e, r.force_N, xs, ys);
  if (xs.size() < 2) return "record " + r.id + " has fewer than two points of increasing strain";
  out.max_strain = xs.back();
  double fmax = 0.0;
  for (double f : ys) fmax = std::max(fmax, f);
  if (strains.empty()) {
    // Up to 95 % of the record's last strain: a run stopped at the same target strain ends a
    // sample or so either side of it, and must still reach the last compared strain.
    constexpr int kPoints = 8;
    for (int k = 1; k <= kPoints; ++k) {
      const double at = 0.95 * out.max_strain * k / kPoints;
      const double f = interpolate_curve(xs, ys, at);
      if (f >= 0.05 * fmax) {
        out.strains.push_back(at);
        out.force_N.push_back(f);
      }
    }
    if (out.strains.empty()) return "record " + r.id + " carries no force above 5 % of its maximum";
  } else {
    for (double at : strains) {
      const double f = interpolate_curve(xs, ys, at);
      if (!std::isfinite(f))
        return "strain " + std::to_string(at) + " is outside the record's curve (0 to " + std::to_string(out.max_strain) + ")";
      if (!(f > 0.0)) return "the record's force at strain " + std::to_string(at) + " is not positive: no relative error";
      out.strains.push_back(at);
      out.force_N.push_back(f);
    }
  }
  if (!r.has_product) return "record " + r.id + " has no product sieve analysis";
  const std::vector<double> pass = r.product.passing_percent();
  for (std::size_t k = 0; k < r.product.sieve_m.size(); ++k) {
    if (!(r.product.sieve_m[k] > 0.0)) continue;
    out.sieve_m.push_back(r.product.sieve_m[k]);
    out.passing_percent.push_back(pass[k]);
  }
  out.t10_percent = s.t10_percent;
  out.t10_reference_m = s.t10_reference_m;
  if (!std::isfinite(out.t10_percent)) return "record " + r.id + " has no t10 (no t10 reference and no feed)";
  out.energy_J_kg = std::isfinite(energy_J_kg) ? energy_J_kg : s.specific_energy_J_kg;
  if (!(out.energy_J_kg > 0.0)) return "record " + r.id + " has no specific energy (mass_g in index.csv)";
  return "";
}

BedComparison compare_bed(const BedMeasured& m, const BedTargetResult& sim) {
  BedComparison c;
  c.ok = sim.ok;
  c.spheres = static_cast<double>(sim.run.spheres);
  c.bonds = static_cast<double>(sim.run.bonds);
  c.broken_bonds = static_cast<double>(sim.run.broken_bonds);
  c.steps = static_cast<double>(sim.run.settle_steps + sim.run.compress_steps);
  if (!sim.ok) return c;
  c.specific_energy_J_kg = sim.specific_energy_J_kg;
  c.t10_final = sim.t10_final;
  std::vector<double> xs, ys;
  monotone_curve(sim.strain, sim.force_N, xs, ys);
  double sum = 0.0;
  bool all = !m.strains.empty();
  for (std::size_t k = 0; k < m.strains.size(); ++k) {
    const double f = interpolate_curve(xs, ys, m.strains[k]);
    c.force_N.push_back(f);
    if (!std::isfinite(f)) all = false;
    else sum += std::pow((f - m.force_N[k]) / m.force_N[k], 2);
  }
  if (all) c.force_distance = std::sqrt(sum / static_cast<double>(m.strains.size()));
  SieveAnalysis product = sim.run.product;
  sum = 0.0;
  for (std::size_t k = 0; k < m.sieve_m.size(); ++k) {
    const double p = product.passing_at(m.sieve_m[k]);
    c.passing_percent.push_back(p);
    sum += std::pow((p - m.passing_percent[k]) / 100.0, 2);
  }
  if (!m.sieve_m.empty() && product.total_kg() > 0.0) c.product_distance = std::sqrt(sum / static_cast<double>(m.sieve_m.size()));
  c.t10_percent = t10_at_energy(sim.run.t10_curve, m.energy_J_kg, &c.energy_reached, true);
  return c;
}

}  // namespace bpmcal::calib
