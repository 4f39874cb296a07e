#include "calibration/labdata/dataset_bytes.hpp"

#include <cstdint>

#include "calibration/util/input_error.hpp"
#include "engine/geometry/byte_stream.hpp"

namespace bpmcal::calib {

namespace {

[[noreturn]] void cut_short(const std::string& file) { throw InputError(file, 0, "", "the bundle reader's answer is cut short"); }

}  // namespace

std::string encode_dataset(const Dataset& ds) {
  engine::ByteWriter w;
  const DatasetInfo& i = ds.info;
  for (const std::string* s : {&i.name, &i.description, &i.rock, &i.provenance, &i.rig, &i.notes}) w.str(*s);
  w.u64(i.synthetic ? 1 : 0);
  for (const double v : {i.density_kg_m3, i.contact_threshold_N, i.compression_limit, i.sample_rate_Hz}) w.num(v);
  w.u64(i.generator.size());
  for (const auto& [k, v] : i.generator) {
    w.str(k);
    w.str(v);
  }
  w.u64(ds.records.size());
  for (const SpbRecord& r : ds.records) {
    w.str(r.id);
    for (const double v : {r.mass_kg, r.height_m, r.gap0_m, r.critical_force_N}) w.num(v);
    w.u64(r.broken ? 1 : 0);
    w.str(r.mode);
    w.str(r.notes);
    w.vec(r.time_s);
    w.vec(r.displacement_m);
    w.vec(r.force_N);
  }
  return std::move(w.out);
}

Dataset decode_dataset(const std::string& bytes, const std::string& file) {
  engine::ByteReader r{bytes, [&file] { cut_short(file); }};
  Dataset ds;
  DatasetInfo& i = ds.info;
  for (std::string* s : {&i.name, &i.description, &i.rock, &i.provenance, &i.rig, &i.notes}) *s = r.str();
  i.synthetic = r.u64() != 0;
  for (double* v : {&i.density_kg_m3, &i.contact_threshold_N, &i.compression_limit, &i.sample_rate_Hz}) *v = r.num();
  const std::size_t keys = r.count(2 * sizeof(std::uint64_t));
  for (std::size_t k = 0; k < keys; ++k) {
    std::string key = r.str();
    i.generator.emplace_back(std::move(key), r.str());
  }
  // A record takes at least 8 words (id size, four doubles, broken, mode and notes sizes).
  const std::size_t records = r.count(8 * sizeof(std::uint64_t));
  ds.records.reserve(records);
  for (std::size_t k = 0; k < records; ++k) {
    SpbRecord rec;
    rec.id = r.str();
    for (double* v : {&rec.mass_kg, &rec.height_m, &rec.gap0_m, &rec.critical_force_N}) *v = r.num();
    rec.broken = r.u64() != 0;
    rec.mode = r.str();
    rec.notes = r.str();
    rec.time_s = r.vec<double>();
    rec.displacement_m = r.vec<double>();
    rec.force_N = r.vec<double>();
    ds.records.push_back(std::move(rec));
  }
  if (r.at != bytes.size()) throw InputError(file, 0, "", "the bundle reader's answer has trailing bytes");
  return ds;
}

}  // namespace bpmcal::calib
