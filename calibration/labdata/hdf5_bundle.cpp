#include "calibration/labdata/hdf5_bundle.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "calibration/labdata/dataset_bytes.hpp"
#include "calibration/util/input_error.hpp"
#include "engine/geometry/format_error.hpp"
#include "engine/geometry/hdf5_attribute_list.hpp"
#include "engine/geometry/hdf5_isolated_call.hpp"
#include "engine/geometry/hdf5_memory_file.hpp"

namespace bpmcal::calib {
namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "bpmcal-spb-bundle";
constexpr int kVersion = 1;

// RAII for hid_t handles.
struct Handle {
  hid_t id = -1;
  herr_t (*close)(hid_t) = nullptr;
  Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id >= 0 && close) close(id);
  }
  operator hid_t() const { return id; }
};

struct Ctx {
  std::string file;
  [[noreturn]] void fail(const std::string& where, const std::string& what) const { throw InputError(file, 0, where, what); }
  hid_t check(hid_t id, const std::string& where) const {
    if (id < 0) fail(where, "HDF5 call failed");
    return id;
  }
  void check(herr_t e, const std::string& where, int) const {
    if (e < 0) fail(where, "HDF5 call failed");
  }
};

using engine::QuietHdf5;

hid_t vlen_string_type() {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

void put_string(const Ctx& c, hid_t obj, const std::string& name, const std::string& v) {
  Handle type(vlen_string_type(), H5Tclose);
  Handle space(c.check(H5Screate(H5S_SCALAR), name), H5Sclose);
  Handle a(c.check(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), name), H5Aclose);
  const char* p = v.c_str();
  c.check(H5Awrite(a, type, &p), name, 0);
}

void put_double(const Ctx& c, hid_t obj, const std::string& name, double v) {
  Handle space(c.check(H5Screate(H5S_SCALAR), name), H5Sclose);
  Handle a(c.check(H5Acreate2(obj, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT), name), H5Aclose);
  c.check(H5Awrite(a, H5T_NATIVE_DOUBLE, &v), name, 0);
}

void put_int(const Ctx& c, hid_t obj, const std::string& name, int v) {
  Handle space(c.check(H5Screate(H5S_SCALAR), name), H5Sclose);
  Handle a(c.check(H5Acreate2(obj, name.c_str(), H5T_STD_I32LE, space, H5P_DEFAULT, H5P_DEFAULT), name), H5Aclose);
  c.check(H5Awrite(a, H5T_NATIVE_INT, &v), name, 0);
}

void put_vector(const Ctx& c, hid_t group, const std::string& name, const std::vector<double>& v) {
  const hsize_t dims[1] = {v.size()};
  Handle space(c.check(H5Screate_simple(1, dims, nullptr), name), H5Sclose);
  Handle d(c.check(H5Dcreate2(group, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), name), H5Dclose);
  if (!v.empty()) c.check(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), name, 0);
}

std::string get_string(const Ctx& c, hid_t obj, const std::string& name) {
  if (H5Aexists(obj, name.c_str()) <= 0) c.fail(name, "missing attribute");
  Handle a(c.check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), name), H5Aclose);
  Handle ftype(c.check(H5Aget_type(a), name), H5Tclose);
  if (H5Tget_class(ftype) != H5T_STRING) c.fail(name, "expected a string attribute");
  if (H5Tis_variable_str(ftype) <= 0) {
    // A fixed-length string (other bpmcal HDF5 files, e.g. a cluster file, write these): read it
    // as such, so that a wrong file is named by its content, not by "HDF5 call failed".
    const std::size_t n = H5Tget_size(ftype);
    if (n == 0 || n > (1u << 20)) c.fail(name, "a string attribute of unexpected size");
    std::string s(n, '\0');
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem, n);
    H5Tset_strpad(mem, H5T_STR_NULLPAD);
    c.check(H5Aread(a, mem, s.data()), name, 0);
    while (!s.empty() && s.back() == '\0') s.pop_back();
    return s;
  }
  Handle type(vlen_string_type(), H5Tclose);
  char* p = nullptr;
  c.check(H5Aread(a, type, &p), name, 0);
  std::string s = p ? p : "";
  if (p) H5free_memory(p);
  return s;
}

double get_double(const Ctx& c, hid_t obj, const std::string& name) {
  if (H5Aexists(obj, name.c_str()) <= 0) c.fail(name, "missing attribute");
  Handle a(c.check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), name), H5Aclose);
  double v = 0;
  c.check(H5Aread(a, H5T_NATIVE_DOUBLE, &v), name, 0);
  return v;
}

int get_int(const Ctx& c, hid_t obj, const std::string& name) {
  if (H5Aexists(obj, name.c_str()) <= 0) c.fail(name, "missing attribute");
  Handle a(c.check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), name), H5Aclose);
  int v = 0;
  c.check(H5Aread(a, H5T_NATIVE_INT, &v), name, 0);
  return v;
}

std::vector<double> get_vector(const Ctx& c, hid_t group, const std::string& name) {
  Handle d(c.check(H5Dopen2(group, name.c_str(), H5P_DEFAULT), name), H5Dclose);
  Handle space(c.check(H5Dget_space(d), name), H5Sclose);
  if (H5Sget_simple_extent_ndims(space) != 1) c.fail(name, "expected a 1-D dataset");
  hsize_t dims[1] = {0};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  // A declared size is not storage: a damaged file may claim 1e18 samples.
  if (dims[0] > 100000000) c.fail(name, "more than 1e8 samples (" + std::to_string(dims[0]) + "): a damaged file?");
  // Nor is a declared element type: libhdf5 sizes its conversion buffer by it (a 4 GB float in a
  // damaged cluster file took 4.2 GB; engine/geometry/cluster_io.cpp, read_dataset).
  Handle ftype(c.check(H5Dget_type(d), name), H5Tclose);
  if (H5Tget_class(ftype) != H5T_FLOAT || H5Tget_size(ftype) > 8) c.fail(name, "expected floating-point values of at most 8 bytes");
  std::vector<double> v(dims[0]);
  if (!v.empty()) c.check(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), name, 0);
  return v;
}

std::string record_group_name(std::size_t i) {
  char b[24];
  std::snprintf(b, sizeof b, "%06zu", i);
  return b;
}

std::string generator_value(hid_t obj, const std::string& name, const std::string& file) {
  return get_string(Ctx{file}, obj, name);
}

}  // namespace

namespace {

void put_info(const Ctx& c, hid_t f, const DatasetInfo& in) {
  Handle info(c.check(H5Gcreate2(f, "info", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "info"), H5Gclose);
  put_string(c, info, "name", in.name);
  put_string(c, info, "description", in.description);
  put_string(c, info, "rock", in.rock);
  put_string(c, info, "provenance", in.provenance);
  put_string(c, info, "rig", in.rig);
  put_string(c, info, "notes", in.notes);
  put_int(c, info, "synthetic", in.synthetic ? 1 : 0);
  put_double(c, info, "density_kg_m3", in.density_kg_m3);
  put_double(c, info, "contact_threshold_N", in.contact_threshold_N);
  put_double(c, info, "compression_limit", in.compression_limit);
  put_double(c, info, "sample_rate_Hz", in.sample_rate_Hz);
  Handle gen(c.check(H5Gcreate2(info, "generator", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "generator"), H5Gclose);
  for (const auto& [k, v] : in.generator) put_string(c, gen, k, v);
}

void put_record(const Ctx& c, hid_t recs, std::size_t i, const SpbRecord& r) {
  Handle g(c.check(H5Gcreate2(recs, record_group_name(i).c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), r.id), H5Gclose);
  put_string(c, g, "id", r.id);
  put_double(c, g, "mass_kg", r.mass_kg);
  put_double(c, g, "height_m", r.height_m);
  put_double(c, g, "gap0_m", r.gap0_m);
  put_double(c, g, "critical_force_N", r.critical_force_N);
  put_int(c, g, "broken", r.broken ? 1 : 0);
  put_string(c, g, "mode", r.mode);
  put_string(c, g, "notes", r.notes);
  put_vector(c, g, "time_s", r.time_s);
  put_vector(c, g, "displacement_m", r.displacement_m);
  put_vector(c, g, "force_N", r.force_N);
}

}  // namespace

// Built in memory and written in one checked step (engine::Hdf5MemoryFile): a full disk ends in
// one line naming the bundle, no temporary left and no HDF5 handle open at exit.
void write_hdf5_bundle(const Dataset& ds, const fs::path& path) {
  QuietHdf5 quiet;
  Ctx c{path.string()};
  try {
    if (path.has_parent_path()) fs::create_directories(path.parent_path());
    engine::Hdf5MemoryFile mf(path);
    const hid_t f = mf.id();
    put_string(c, f, "format", kFormat);
    put_int(c, f, "format_version", kVersion);
    put_info(c, f, ds.info);
    Handle recs(c.check(H5Gcreate2(f, "records", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "records"), H5Gclose);
    put_int(c, recs, "count", static_cast<int>(ds.records.size()));
    for (std::size_t i = 0; i < ds.records.size(); ++i) put_record(c, recs, i, ds.records[i]);
    mf.write();
  } catch (const engine::FormatError& e) {
    throw InputError(e.what());
  } catch (const fs::filesystem_error& e) {
    throw InputError(path.string(), 0, "", std::string("cannot create the folder: ") + e.code().message());
  }
}

bool is_hdf5_bundle(const fs::path& path) {
  QuietHdf5 quiet;
  return H5Fis_hdf5(path.c_str()) > 0;
}

namespace {

// The read itself, run in a child process by read_hdf5_bundle; sources are set by the caller.
Dataset read_bundle_here(const fs::path& path) {
  QuietHdf5 quiet;
  Ctx c{path.string()};
  if (H5Fis_hdf5(path.c_str()) <= 0) c.fail("", "not an HDF5 file (an SPB bundle must be one)");
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (f.id < 0) c.fail("", "cannot open the bundle");
  if (const std::string fmt = get_string(c, f, "format"); fmt != kFormat)
    c.fail("format", std::string("expected \"") + kFormat + "\", found \"" + fmt + "\" (not an SPB data set bundle)");
  if (get_int(c, f, "format_version") != kVersion) c.fail("format_version", "expected version 1");
  Dataset ds;
  DatasetInfo& in = ds.info;
  Handle info(c.check(H5Gopen2(f, "info", H5P_DEFAULT), "info"), H5Gclose);
  in.name = get_string(c, info, "name");
  in.description = get_string(c, info, "description");
  in.rock = get_string(c, info, "rock");
  in.provenance = get_string(c, info, "provenance");
  in.rig = get_string(c, info, "rig");
  in.notes = get_string(c, info, "notes");
  in.synthetic = get_int(c, info, "synthetic") != 0;
  in.density_kg_m3 = get_double(c, info, "density_kg_m3");
  in.contact_threshold_N = get_double(c, info, "contact_threshold_N");
  in.compression_limit = get_double(c, info, "compression_limit");
  in.sample_rate_Hz = get_double(c, info, "sample_rate_Hz");
  {
    Handle gen(c.check(H5Gopen2(info, "generator", H5P_DEFAULT), "info/generator"), H5Gclose);
    // Listed in a child process: a damaged header can crash libhdf5 there (hdf5_attribute_list.hpp).
    try {
      in.generator = engine::list_string_attributes(gen, c.file, generator_value);
    } catch (const engine::FormatError& e) {
      throw InputError(e.what());
    }
    std::sort(in.generator.begin(), in.generator.end());
  }
  Handle recs(c.check(H5Gopen2(f, "records", H5P_DEFAULT), "records"), H5Gclose);
  const int count = get_int(c, recs, "count");
  for (int i = 0; i < count; ++i) {
    const std::string gname = record_group_name(static_cast<std::size_t>(i));
    Handle g(c.check(H5Gopen2(recs, gname.c_str(), H5P_DEFAULT), "records/" + gname), H5Gclose);
    SpbRecord r;
    r.id = get_string(c, g, "id");
    r.mass_kg = get_double(c, g, "mass_kg");
    r.height_m = get_double(c, g, "height_m");
    r.gap0_m = get_double(c, g, "gap0_m");
    r.critical_force_N = get_double(c, g, "critical_force_N");
    r.broken = get_int(c, g, "broken") != 0;
    r.mode = get_string(c, g, "mode");
    r.notes = get_string(c, g, "notes");
    r.time_s = get_vector(c, g, "time_s");
    r.displacement_m = get_vector(c, g, "displacement_m");
    r.force_N = get_vector(c, g, "force_N");
    if (r.time_s.size() != r.force_N.size() || r.displacement_m.size() != r.force_N.size())
      c.fail("records/" + gname, "time_s, displacement_m and force_N differ in length");
    ds.records.push_back(std::move(r));
  }
  return ds;
}

}  // namespace

// Read in a child process with a CPU-time limit (engine/geometry/hdf5_isolated_call.hpp): libhdf5
// loops forever on some damaged bundles (tests/fuzz/regressions/hdf5_bundle/) and crashes on
// others; either becomes a refusal naming the file, and this process never opens the file.
Dataset read_hdf5_bundle(const fs::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  const auto bytes_on_disk = fs::file_size(path, ec);
  std::string bytes;
  try {
    bytes = engine::run_isolated(
        file, "reading the bundle", [&] { return encode_dataset(read_bundle_here(path)); },
        engine::hdf5_cpu_limit_s(ec ? 0 : bytes_on_disk));
  } catch (const engine::FormatError& e) {
    throw InputError(e.what());
  }
  Dataset ds = decode_dataset(bytes, file);
  for (std::size_t i = 0; i < ds.records.size(); ++i) {
    RecordSource src;
    src.index_file = file + ":/records/" + record_group_name(i);
    ds.sources.push_back(std::move(src));
  }
  return ds;
}

}  // namespace bpmcal::calib
