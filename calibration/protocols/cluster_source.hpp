#pragma once
// Where cluster templates come from for the protocols: plain sphere files (`x y z r` in metres,
// data/bench/README.md), and a small generated rock for benchmarks and tests when no shipped
// cluster is at hand: a bimodal packing (thesis 3.2.1 iv-v, engine/geometry radius-growth
// packing) carved by an ellipsoid selection space (thesis 3.2.1 vii-viii).
#include <cstdint>
#include <filesystem>

#include "calibration/protocols/spb_protocol.hpp"

namespace bpmcal::calib {

// Reads a cluster file with engine/geometry/cluster_io.hpp: HDF5 (.h5), the thesis format (first
// line the sphere count, then x y z radius-scale with radius = scale x r_nominal), or a plain
// sphere file (x y z r in metres). InputError naming the file and line on bad input. A bond
// network stored in an HDF5 cluster is not used: the protocol forms bonds at t_bond itself.
ClusterTemplate read_cluster_template(const std::filesystem::path& path, double r_nominal = 1e-3);

struct GeneratedRockParams {
  Eigen::Vector3d semi_axes{16e-3, 14.5e-3, 13e-3};  // ellipsoid selection space (m)
  double unit = 0.83e-3;   // nominal fraction radius (m): thesis_bimodal(unit) radii
  double fraction = 0.58;  // packing solid fraction (-)
  std::uint64_t seed = 26;
};

// A bimodal cluster inside an ellipsoid, centred on the origin (deterministic in seed).
ClusterTemplate generated_rock(const GeneratedRockParams& p);

// A ball of equal spheres of radius r on a face-centred cubic lattice (nearest neighbours
// touching), every lattice site whose centre lies within `ball_radius` of the origin: an exact,
// regular bond network for tests.
ClusterTemplate fcc_ball(double r, double ball_radius);

}  // namespace bpmcal::calib
