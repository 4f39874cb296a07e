#pragma once
// A cluster template (a meta-particle, thesis 3.2.1 viii–ix): fraction spheres in the rock's
// local frame, and optionally the bond network between them. The bond network is plain arrays
// (pairs and per-bond named values with units) so that the bond code can fill and read it
// without this library knowing bond physics.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace bpmcal::engine {

struct BondValues {
  std::string name;            // e.g. "radius"
  std::string unit;            // e.g. "m"
  std::vector<double> values;  // one per bond
};

struct BondNetwork {
  std::vector<std::array<std::uint32_t, 2>> pairs;  // sphere indices (0-based), i < j
  std::vector<BondValues> values;                   // each of pairs.size() entries
  bool empty() const { return pairs.empty(); }
};

struct ClusterTemplate {
  std::string name;                        // e.g. the file stem, written into the outputs
  std::vector<Eigen::Vector3d> positions;  // sphere centres in the template frame (m)
  std::vector<double> radii;               // (m)
  BondNetwork bonds;
  // Free-form provenance echoed into files (e.g. the command and options that made it).
  std::vector<std::pair<std::string, std::string>> metadata;
  // Volume of the solid rock the spheres stand for (m^3, template frame): the shape they were
  // carved from. The spheres fill only part of it (a packing fraction of ~0.65), so the rock's
  // mass is density x this, not density x solid_volume() (thesis 8, future work 3: mass
  // conservation). NaN where the source does not say; the spheres' own volume stands in then.
  double envelope_volume = std::numeric_limits<double>::quiet_NaN();

  std::size_t size() const { return positions.size(); }
  double solid_volume() const;          // sum of sphere volumes (m^3)
  Eigen::Vector3d volume_centre() const;  // volume-weighted centre of the spheres (m)
};

// The envelope volume (m^3) stated in `bpmcal cluster`'s result line ("..., envelope volume
// 1.41372e-05 m^3, ..."), which its xyzr files carry as a comment and its HDF5 files as the
// metadata "result"; NaN when the text has none. Not checked here: see read_xyzr.
double envelope_volume_in(const std::string& text);

}  // namespace bpmcal::engine
