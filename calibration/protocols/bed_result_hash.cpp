#include "calibration/protocols/bed_result_hash.hpp"

#include <cstring>

namespace bpmcal::calib {

std::uint64_t bed_result_hash(const BedResult& r) {
  std::uint64_t h = 1469598103934665603ull;
  auto add = [&](double v) {
    unsigned char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    for (unsigned char c : b) h = (h ^ c) * 1099511628211ull;
  };
  for (const BedSample& s : r.samples) {
    add(s.time_s);
    add(s.travel_m);
    add(s.force_N);
    add(s.work_J);
    add(static_cast<double>(s.broken_bonds));
  }
  for (const BedEnergyPoint& p : r.t10_curve) {
    add(p.specific_energy_J_kg);
    add(p.t10_percent);
  }
  for (double m : r.product.retained_kg) add(m);
  for (const auto& f : r.fragments.fragments) add(f.mass);
  add(r.settle_time_s);
  return h;
}

}  // namespace bpmcal::calib
