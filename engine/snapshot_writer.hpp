#pragma once
// Particle snapshots: one HDF5 file (`NAME.h5`, a group per snapshot with position_m (N x 3),
// velocity_m_per_s (N x 3), angular_velocity_rad_per_s (N x 3), radius_m (N) and id (N)) and an
// XDMF file beside it (`NAME.xmf`, a temporal collection of polyvertex grids) that ParaView
// opens directly as a time series. The XDMF file is rewritten after every snapshot, so a run
// stopped early still leaves a readable series.
#include <filesystem>
#include <string>
#include <vector>

#include "engine/spheres.hpp"

namespace bpmcal::engine {

class SnapshotWriter {
public:
  // Creates (truncates) DIR/NAME.h5. Throws std::runtime_error when HDF5 cannot create it.
  SnapshotWriter(const std::filesystem::path& dir, const std::string& name = "snapshots");
  ~SnapshotWriter();
  SnapshotWriter(const SnapshotWriter&) = delete;
  SnapshotWriter& operator=(const SnapshotWriter&) = delete;

  void write(const Spheres& s, double time);
  std::size_t count() const { return times_.size(); }

private:
  void write_xdmf() const;
  std::filesystem::path dir_;
  std::string name_;
  long long file_ = -1;  // hid_t
  std::vector<double> times_;
  std::vector<std::size_t> sizes_;
};

}  // namespace bpmcal::engine
