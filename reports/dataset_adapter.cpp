#include "reports/dataset_adapter.hpp"

#include <cmath>

namespace bpmcal::reports {

DatasetView dataset_view(const calib::Dataset& ds, const calib::DatasetAnalysis& an,
                         const std::string& source) {
  DatasetView v;
  const calib::DatasetInfo& info = ds.info;
  v.name = info.name.empty() ? source : info.name;
  v.description = info.description;
  v.rock = info.rock;
  v.source = source;
  v.synthetic = info.synthetic;
  v.density_kg_m3 = info.density_kg_m3;
  v.contact_threshold_N = info.contact_threshold_N;
  v.compression_limit = info.compression_limit;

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
  return v;
}

}  // namespace bpmcal::reports
