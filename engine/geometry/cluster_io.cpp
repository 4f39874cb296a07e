#include "engine/geometry/cluster_io.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "engine/geometry/cluster_bytes.hpp"
#include "engine/geometry/format_error.hpp"
#include "engine/geometry/hdf5_attribute_list.hpp"
#include "engine/geometry/hdf5_isolated_call.hpp"
#include "engine/geometry/hdf5_memory_file.hpp"

namespace bpmcal::engine {

namespace {

std::string fmt17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::ifstream open_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw FormatError(path.string(), 0, "cannot open the file");
  return in;
}

bool blank_or_comment(const std::string& line) {
  const auto p = line.find_first_not_of(" \t\r");
  return p == std::string::npos || line[p] == '#';
}

// Parses exactly n numbers from a line; false if fewer, more, or not numbers.
bool parse_numbers(const std::string& line, int n, double* out) {
  std::istringstream s(line);
  for (int k = 0; k < n; ++k)
    if (!(s >> out[k]) || !std::isfinite(out[k])) return false;
  std::string rest;
  return !(s >> rest);
}

}  // namespace

std::string thesis_cluster_text(const ClusterTemplate& c, double r_nominal) {
  std::string out = std::to_string(c.size()) + "\n";
  for (std::size_t i = 0; i < c.size(); ++i) {
    const auto& x = c.positions[i];
    out += fmt17(x.x()) + " " + fmt17(x.y()) + " " + fmt17(x.z()) + " " + fmt17(c.radii[i] / r_nominal) + "\n";
  }
  return out;
}

ClusterTemplate read_thesis_cluster(const std::filesystem::path& path, double r_nominal) {
  auto in = open_text(path);
  const std::string file = path.string();
  std::string line;
  long lineno = 0;
  long count = -1;
  while (std::getline(in, line)) {
    ++lineno;
    if (blank_or_comment(line)) continue;
    std::istringstream s(line);
    std::string rest;
    if (!(s >> count) || (s >> rest) || count < 0)
      throw FormatError(file, lineno, "expected the sphere count (a non-negative integer) on the first line");
    break;
  }
  if (count < 0) throw FormatError(file, lineno, "empty file: expected the sphere count on the first line");
  ClusterTemplate c;
  while (std::getline(in, line)) {
    ++lineno;
    if (blank_or_comment(line)) continue;
    double v[4];
    if (!parse_numbers(line, 4, v)) throw FormatError(file, lineno, "expected 4 numbers: x y z radius-scale");
    if (!(v[3] > 0.0)) throw FormatError(file, lineno, "radius-scale = " + fmt17(v[3]) + " must be > 0");
    if (static_cast<long>(c.size()) == count)
      throw FormatError(file, lineno, "more sphere rows than the count " + std::to_string(count) + " on the first line");
    c.positions.emplace_back(v[0], v[1], v[2]);
    c.radii.push_back(v[3] * r_nominal);
  }
  if (static_cast<long>(c.size()) != count)
    throw FormatError(file, lineno, "the first line says " + std::to_string(count) + " spheres but " +
                                        std::to_string(c.size()) + " rows follow");
  return c;
}

std::string xyzr_text(const ClusterTemplate& c) {
  std::string out = "# x_m y_m z_m r_m\n";
  for (std::size_t i = 0; i < c.size(); ++i) {
    const auto& x = c.positions[i];
    out += fmt17(x.x()) + " " + fmt17(x.y()) + " " + fmt17(x.z()) + " " + fmt17(c.radii[i]) + "\n";
  }
  return out;
}

namespace {

// A stated envelope volume must be a volume that holds the spheres: finite, and at least their
// own (a packing fraction of at most 1).
void check_envelope(const ClusterTemplate& c, const std::string& file, long lineno) {
  if (std::isnan(c.envelope_volume)) return;
  if (!(c.envelope_volume > 0.0) || !std::isfinite(c.envelope_volume) || c.envelope_volume < c.solid_volume())
    throw FormatError(file, lineno, "envelope volume " + fmt17(c.envelope_volume) + " m^3: expected a finite volume at least the spheres' own (" +
                                        fmt17(c.solid_volume()) + " m^3)");
}

}  // namespace

ClusterTemplate read_xyzr(const std::filesystem::path& path) {
  auto in = open_text(path);
  const std::string file = path.string();
  ClusterTemplate c;
  std::string line;
  long lineno = 0, envelope_line = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (blank_or_comment(line)) {
      // `bpmcal cluster`'s result comment states the shape's volume (cluster_template.hpp).
      if (const double v = envelope_volume_in(line); !std::isnan(v) && envelope_line == 0) c.envelope_volume = v, envelope_line = lineno;
      else if (line.find("envelope volume ") != std::string::npos && envelope_line == 0)
        throw FormatError(file, lineno, "envelope volume: expected a number of m^3 after it");
      continue;
    }
    double v[4];
    if (!parse_numbers(line, 4, v)) throw FormatError(file, lineno, "expected 4 numbers: x y z r (metres)");
    if (!(v[3] > 0.0)) throw FormatError(file, lineno, "radius r = " + fmt17(v[3]) + " m must be > 0");
    c.positions.emplace_back(v[0], v[1], v[2]);
    c.radii.push_back(v[3]);
  }
  if (c.size() == 0) throw FormatError(file, 0, "no spheres in the file");
  check_envelope(c, file, envelope_line);
  return c;
}

// ---- HDF5 ------------------------------------------------------------------------------------

namespace {

// Closes an HDF5 handle on scope exit.
struct H5Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  H5Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~H5Handle() {
    if (id >= 0) close(id);
  }
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  operator hid_t() const { return id; }
};

void check(bool ok, const std::string& file, const std::string& what) {
  if (!ok) throw FormatError(file, 0, what);
}

void write_string_attr(hid_t obj, const std::string& name, const std::string& value, const std::string& file) {
  H5Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type, std::max<std::size_t>(1, value.size()));
  H5Tset_strpad(type, H5T_STR_NULLPAD);
  H5Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  H5Handle attr(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  check(attr >= 0 && H5Awrite(attr, type, value.data()) >= 0, file, "cannot write attribute " + name);
}

std::string read_string_attr(hid_t obj, const std::string& name, const std::string& file) {
  H5Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
  check(attr >= 0, file, "missing attribute " + name);
  H5Handle type(H5Aget_type(attr), H5Tclose);
  check(H5Tget_class(type) == H5T_STRING, file, "attribute " + name + " is not a string");
  check(!H5Tis_variable_str(type), file, "attribute " + name + ": variable-length strings are not supported");
  const std::size_t n = H5Tget_size(type);
  std::string s(n, '\0');
  H5Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mem, n);
  H5Tset_strpad(mem, H5T_STR_NULLPAD);
  check(H5Aread(attr, mem, s.data()) >= 0, file, "cannot read attribute " + name);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

void write_dataset(hid_t group, const std::string& name, hid_t type, int rank, const hsize_t* dims,
                   const void* data, const std::string& unit, const std::string& file) {
  H5Handle space(H5Screate_simple(rank, dims, nullptr), H5Sclose);
  H5Handle ds(H5Dcreate2(group, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  check(ds >= 0, file, "cannot create dataset " + name);
  if (dims[0] > 0) check(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0, file, "cannot write " + name);
  if (!unit.empty()) write_string_attr(ds, "unit", unit, file);
}

// Reads a dataset of `rank` with the trailing dimension `cols` (rank 2) into `out`.
template <class T>
std::vector<T> read_dataset(hid_t loc, const std::string& name, hid_t memtype, int rank, hsize_t cols,
                            const std::string& file) {
  H5Handle ds(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose);
  check(ds >= 0, file, "missing dataset " + name);
  H5Handle space(H5Dget_space(ds), H5Sclose);
  hsize_t dims[2] = {0, 0};
  check(H5Sget_simple_extent_ndims(space) == rank, file, name + ": expected rank " + std::to_string(rank));
  H5Sget_simple_extent_dims(space, dims, nullptr);
  if (rank == 2) check(dims[1] == cols, file, name + ": expected " + std::to_string(cols) + " columns");
  // A declared size is not storage: a damaged file may claim 1e18 rows.
  check(dims[0] <= 100000000, file, name + ": more than 1e8 rows (" + std::to_string(dims[0]) + "): a damaged file?");
  // Nor is a declared element type: libhdf5 sizes its conversion buffer by it, and a damaged file
  // declaring a 4 GB float made H5Dread take 4.2 GB and 10 s before failing (fuzz_cluster_h5,
  // tests/fuzz/regressions/cluster_h5/float_of_4_gb_conversion_buffer.h5).
  H5Handle ftype(H5Dget_type(ds), H5Tclose);
  const bool is_float = H5Tget_class(memtype) == H5T_FLOAT;
  check(ftype >= 0 && H5Tget_class(ftype) == H5Tget_class(memtype) && H5Tget_size(ftype) <= 8, file,
        name + ": expected " + (is_float ? "floating-point" : "integer") + " values of at most 8 bytes");
  std::vector<T> out(dims[0] * (rank == 2 ? cols : 1));
  if (!out.empty()) check(H5Dread(ds, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) >= 0, file, "cannot read " + name);
  return out;
}


// The value of a metadata attribute ("" for the others, which are read by name elsewhere).
std::string read_meta_attr(hid_t obj, const std::string& name, const std::string& file) {
  return name.rfind("meta:", 0) == 0 ? read_string_attr(obj, name, file) : std::string();
}

}  // namespace

void write_cluster_h5(const std::filesystem::path& path, const ClusterTemplate& c) {
  QuietHdf5 quiet;
  const std::string file = path.string();
  Hdf5MemoryFile mf(path);
  const hid_t f = mf.id();
  write_string_attr(f, "format", "bpmcal-cluster", file);
  write_string_attr(f, "version", "1", file);
  for (const auto& [k, v] : c.metadata) write_string_attr(f, "meta:" + k, v, file);
  {
    H5Handle sph(H5Gcreate2(f, "spheres", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    check(sph >= 0, file, "cannot create group spheres");
    std::vector<double> xyz;
    xyz.reserve(3 * c.size());
    for (const auto& x : c.positions) xyz.insert(xyz.end(), {x.x(), x.y(), x.z()});
    const hsize_t d2[2] = {c.size(), 3}, d1[1] = {c.size()};
    write_dataset(sph, "position", H5T_NATIVE_DOUBLE, 2, d2, xyz.data(), "m", file);
    write_dataset(sph, "radius", H5T_NATIVE_DOUBLE, 1, d1, c.radii.data(), "m", file);
  }
  if (!c.bonds.empty()) {
    H5Handle bonds(H5Gcreate2(f, "bonds", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    check(bonds >= 0, file, "cannot create group bonds");
    const hsize_t p2[2] = {c.bonds.pairs.size(), 2}, p1[1] = {c.bonds.pairs.size()};
    write_dataset(bonds, "pairs", H5T_NATIVE_UINT32, 2, p2, c.bonds.pairs.data(), "", file);
    H5Handle vals(H5Gcreate2(bonds, "values", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    for (const auto& v : c.bonds.values)
      write_dataset(vals, v.name, H5T_NATIVE_DOUBLE, 1, p1, v.values.data(), v.unit, file);
  }
  mf.write();
}

namespace {

ClusterTemplate read_cluster_here(const std::filesystem::path& path) {
  QuietHdf5 quiet;
  const std::string file = path.string();
  std::error_code ec;  // no filesystem_error on a name the system refuses (too long)
  check(std::filesystem::exists(path, ec), file, "cannot open the file");
  check(H5Fis_hdf5(file.c_str()) > 0, file, "not an HDF5 file");
  H5Handle f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  check(f >= 0, file, "cannot open the HDF5 file");
  check(read_string_attr(f, "format", file) == "bpmcal-cluster", file, "attribute format is not bpmcal-cluster");
  ClusterTemplate c;
  // Metadata attributes, in name order, listed in a child process (hdf5_attribute_list.hpp: a
  // damaged header can crash libhdf5 there).
  for (const auto& [n, v] : list_string_attributes(f, file, read_meta_attr))
    if (n.rfind("meta:", 0) == 0) c.metadata.emplace_back(n.substr(5), v);
  const auto xyz = read_dataset<double>(f, "spheres/position", H5T_NATIVE_DOUBLE, 2, 3, file);
  c.radii = read_dataset<double>(f, "spheres/radius", H5T_NATIVE_DOUBLE, 1, 1, file);
  check(xyz.size() == 3 * c.radii.size(), file, "spheres/position and spheres/radius differ in length");
  for (std::size_t i = 0; i < c.radii.size(); ++i) {
    c.positions.emplace_back(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    check(c.radii[i] > 0.0, file, "spheres/radius[" + std::to_string(i) + "] must be > 0");
  }
  if (H5Lexists(f, "bonds", H5P_DEFAULT) > 0) {
    const auto pairs = read_dataset<std::uint32_t>(f, "bonds/pairs", H5T_NATIVE_UINT32, 2, 2, file);
    for (std::size_t b = 0; b < pairs.size() / 2; ++b) {
      check(pairs[2 * b] < c.size() && pairs[2 * b + 1] < c.size(), file,
            "bonds/pairs[" + std::to_string(b) + "] names a sphere beyond the " + std::to_string(c.size()));
      c.bonds.pairs.push_back({pairs[2 * b], pairs[2 * b + 1]});
    }
    H5Handle vals(H5Gopen2(f, "bonds/values", H5P_DEFAULT), H5Gclose);
    if (vals >= 0) {
      H5G_info_t gi;
      H5Gget_info(vals, &gi);
      for (hsize_t k = 0; k < gi.nlinks; ++k) {
        char name[256];
        if (H5Lget_name_by_idx(vals, ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name, H5P_DEFAULT) < 0) continue;
        BondValues v;
        v.name = name;
        v.values = read_dataset<double>(vals, name, H5T_NATIVE_DOUBLE, 1, 1, file);
        check(v.values.size() == c.bonds.pairs.size(), file, "bonds/values/" + v.name + " differs in length from bonds/pairs");
        H5Handle ds(H5Dopen2(vals, name, H5P_DEFAULT), H5Dclose);
        if (H5Aexists(ds, "unit") > 0) v.unit = read_string_attr(ds, "unit", file);
        c.bonds.values.push_back(std::move(v));
      }
    }
  }
  return c;
}

}  // namespace

// Read in a child process with a CPU-time limit (hdf5_isolated_call.hpp), as a data set's bundle
// is: libhdf5 over-reads a damaged object header opening an attribute by name (H5Aopen ->
// H5O__attr_open_by_name -> H5O__msg_iterate_real, found by fuzz_cluster_h5 reading in process;
// tests/fuzz/regressions/cluster_h5/h5aopen_format_heap_overflow.h5), not only listing them, so
// this process makes no libhdf5 call on the file.
ClusterTemplate read_cluster_h5(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  const auto bytes_on_disk = std::filesystem::file_size(path, ec);
  const std::string bytes = run_isolated(
      file, "reading the cluster", [&] { return encode_cluster(read_cluster_here(path)); },
      hdf5_cpu_limit_s(ec ? 0 : bytes_on_disk));
  ClusterTemplate c = decode_cluster(bytes, file);
  for (const auto& [k, v] : c.metadata)
    if (k == "result") c.envelope_volume = envelope_volume_in(v);
  check_envelope(c, file, 0);
  return c;
}

}  // namespace bpmcal::engine
