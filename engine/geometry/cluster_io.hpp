#pragma once
// Cluster and sphere files.
//
// Thesis cluster format (thesis 3.2.1 ix): the first line is the sphere count, then one row per
// sphere "x y z radius-scale". Unit convention (the thesis leaves it to EDEM's template
// particle): x, y, z in metres in the cluster's frame, and radius-scale = radius / r_nominal,
// the scale factor applied to a template "Fraction" sphere of radius r_nominal; bpmcal's
// default r_nominal is 1 mm, so the scale reads as the radius in millimetres (the thesis
// example, x ~ 0.0165 m with scale 2.418, fits that). Numbers are written with 17 significant
// digits so that a round trip is exact.
//
// Plain sphere file (.xyzr, data/bench/): one sphere per line "x y z r", all in metres; blank
// lines and lines starting with '#' are ignored.
//
// HDF5 cluster (.h5), layout version 1:
//   attributes on /: format = "bpmcal-cluster", version = 1, and one string attribute per
//                    metadata entry (prefixed "meta:")
//   /spheres/position   float64 [N][3], attribute unit = "m"
//   /spheres/radius     float64 [N],    attribute unit = "m"
//   /bonds/pairs        uint32  [M][2]  (0-based sphere indices; the group exists only when M > 0)
//   /bonds/values/NAME  float64 [M],    attribute unit
// All readers throw FormatError naming the file (and line for text) on malformed input.
#include <filesystem>
#include <string>

#include "engine/geometry/cluster_template.hpp"

namespace bpmcal::engine {

std::string thesis_cluster_text(const ClusterTemplate& c, double r_nominal = 1e-3);
ClusterTemplate read_thesis_cluster(const std::filesystem::path& path, double r_nominal = 1e-3);

std::string xyzr_text(const ClusterTemplate& c);
ClusterTemplate read_xyzr(const std::filesystem::path& path);

// Writes through a temporary sibling and a rename, so a reader never sees a partial file.
void write_cluster_h5(const std::filesystem::path& path, const ClusterTemplate& c);
ClusterTemplate read_cluster_h5(const std::filesystem::path& path);

}  // namespace bpmcal::engine
