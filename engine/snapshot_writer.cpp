#include "engine/snapshot_writer.hpp"

#include <hdf5.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace bpmcal::engine {

namespace {

std::string group_name(std::size_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "snapshot_%06zu", k);
  return buf;
}

void write_dataset(hid_t group, const char* name, hid_t type, int rank, const hsize_t* dims,
                   const void* data) {
  const hid_t space = H5Screate_simple(rank, dims, nullptr);
  const hid_t ds = H5Dcreate2(group, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (ds < 0) {
    H5Sclose(space);
    throw std::runtime_error(std::string("HDF5: cannot create dataset ") + name);
  }
  H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  H5Dclose(ds);
  H5Sclose(space);
}

}  // namespace

SnapshotWriter::SnapshotWriter(const std::filesystem::path& dir, const std::string& name)
    : dir_(dir), name_(name) {
  const std::string path = (dir_ / (name_ + ".h5")).string();
  file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) throw std::runtime_error("HDF5: cannot create " + path);
}

SnapshotWriter::~SnapshotWriter() {
  if (file_ >= 0) H5Fclose(static_cast<hid_t>(file_));
}

void SnapshotWriter::write(const Spheres& s, double time) {
  const std::size_t n = s.size();
  const hid_t g = H5Gcreate2(static_cast<hid_t>(file_), group_name(times_.size()).c_str(),
                             H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) throw std::runtime_error("HDF5: cannot create a snapshot group");
  std::vector<double> buf(3 * n);
  const hsize_t d3[2] = {n, 3}, d1[1] = {n};
  auto vec3 = [&](const std::vector<Vec3>& v, const char* nm) {
    for (std::size_t k = 0; k < n; ++k)
      for (int c = 0; c < 3; ++c) buf[3 * k + c] = v[k][c];
    write_dataset(g, nm, H5T_NATIVE_DOUBLE, 2, d3, buf.data());
  };
  vec3(s.x, "position_m");
  vec3(s.v, "velocity_m_per_s");
  vec3(s.w, "angular_velocity_rad_per_s");
  write_dataset(g, "radius_m", H5T_NATIVE_DOUBLE, 1, d1, s.radius.data());
  write_dataset(g, "id", H5T_NATIVE_UINT64, 1, d1, s.id.data());
  const hid_t as = H5Screate(H5S_SCALAR);
  const hid_t at = H5Acreate2(g, "time_s", H5T_NATIVE_DOUBLE, as, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(at, H5T_NATIVE_DOUBLE, &time);
  H5Aclose(at);
  H5Sclose(as);
  H5Gclose(g);
  H5Fflush(static_cast<hid_t>(file_), H5F_SCOPE_GLOBAL);
  times_.push_back(time);
  sizes_.push_back(n);
  write_xdmf();
}

void SnapshotWriter::write_xdmf() const {
  const std::string h5 = name_ + ".h5";
  std::ofstream x(dir_ / (name_ + ".xmf"), std::ios::trunc);
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
       "  <Grid Name=\"spheres\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < times_.size(); ++k) {
    const std::string g = group_name(k);
    const std::size_t n = sizes_[k];
    char t[64];
    std::snprintf(t, sizeof t, "%.17g", times_[k]);
    x << "   <Grid Name=\"" << g << "\" GridType=\"Uniform\">\n"
      << "    <Time Value=\"" << t << "\"/>\n"
      << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
      << "    <Geometry GeometryType=\"XYZ\">\n"
      << "     <DataItem Dimensions=\"" << n << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
      << h5 << ":/" << g << "/position_m</DataItem>\n    </Geometry>\n";
    auto attr = [&](const char* name, const char* ds, bool vector, const char* type, int prec) {
      x << "    <Attribute Name=\"" << name << "\" AttributeType=\"" << (vector ? "Vector" : "Scalar")
        << "\" Center=\"Node\">\n     <DataItem Dimensions=\"" << n << (vector ? " 3" : "")
        << "\" NumberType=\"" << type << "\" Precision=\"" << prec << "\" Format=\"HDF\">" << h5
        << ":/" << g << "/" << ds << "</DataItem>\n    </Attribute>\n";
    };
    attr("radius_m", "radius_m", false, "Float", 8);
    attr("velocity_m_per_s", "velocity_m_per_s", true, "Float", 8);
    attr("angular_velocity_rad_per_s", "angular_velocity_rad_per_s", true, "Float", 8);
    attr("id", "id", false, "UInt", 8);
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
}

}  // namespace bpmcal::engine
