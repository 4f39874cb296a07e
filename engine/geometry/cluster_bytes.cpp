#include "engine/geometry/cluster_bytes.hpp"

#include <cstdint>

#include "engine/geometry/byte_stream.hpp"
#include "engine/geometry/format_error.hpp"

namespace bpmcal::engine {

namespace {

[[noreturn]] void cut_short(const std::string& file) { throw FormatError(file, 0, "the cluster reader's answer is cut short"); }

}  // namespace

std::string encode_cluster(const ClusterTemplate& c) {
  ByteWriter w;
  w.u64(c.metadata.size());
  for (const auto& [k, v] : c.metadata) {
    w.str(k);
    w.str(v);
  }
  std::vector<double> xyz;
  xyz.reserve(3 * c.positions.size());
  for (const auto& p : c.positions) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
  w.vec(xyz);
  w.vec(c.radii);
  w.vec(c.bonds.pairs);
  w.u64(c.bonds.values.size());
  for (const BondValues& v : c.bonds.values) {
    w.str(v.name);
    w.str(v.unit);
    w.vec(v.values);
  }
  return w.out;
}

ClusterTemplate decode_cluster(const std::string& bytes, const std::string& file) {
  ByteReader r{bytes, [&file] { cut_short(file); }};
  ClusterTemplate c;
  const std::size_t meta = r.count(2 * sizeof(std::uint64_t));
  for (std::size_t k = 0; k < meta; ++k) {
    std::string key = r.str();
    c.metadata.emplace_back(std::move(key), r.str());
  }
  const auto xyz = r.vec<double>();
  if (xyz.size() % 3 != 0) cut_short(file);
  for (std::size_t i = 0; i < xyz.size(); i += 3) c.positions.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);
  c.radii = r.vec<double>();
  c.bonds.pairs = r.vec<std::array<std::uint32_t, 2>>();
  const std::size_t sets = r.count(3 * sizeof(std::uint64_t));
  for (std::size_t k = 0; k < sets; ++k) {
    BondValues v;
    v.name = r.str();
    v.unit = r.str();
    v.values = r.vec<double>();
    c.bonds.values.push_back(std::move(v));
  }
  if (r.at != bytes.size()) cut_short(file);
  return c;
}

}  // namespace bpmcal::engine
