#pragma once
// Plain sphere files, one sphere a line: `x y z r` in metres (data/bench/README.md). Blank lines
// and lines starting with '#' are skipped. The format any DEM code can read, so that bpmcal and
// its peers start from the very same state.
#include <filesystem>
#include <vector>

#include "engine/spheres.hpp"

namespace bpmcal::calib {

struct SphereRecord {
  engine::Vec3 x;  // centre (m)
  double r;        // radius (m)
  long line;       // source line (for messages)
};

// Throws InputError "FILE:LINE: ..." on a malformed line or a non-positive radius.
std::vector<SphereRecord> read_sphere_file(const std::filesystem::path& path);

}  // namespace bpmcal::calib
