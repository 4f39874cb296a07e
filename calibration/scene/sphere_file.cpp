#include "calibration/scene/sphere_file.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "calibration/util/input_error.hpp"

namespace bpmcal::calib {

std::vector<SphereRecord> read_sphere_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), 0, "", "cannot open the sphere file");
  std::vector<SphereRecord> out;
  std::string line;
  long no = 0;
  while (std::getline(in, line)) {
    ++no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream s(line);
    double x, y, z, r;
    std::string rest;
    if (!(s >> x >> y >> z >> r) || (s >> rest))
      throw InputError(path.string(), no, "", "expected four numbers `x y z r` (m), found '" + line + "'");
    if (!(r > 0.0) || !std::isfinite(r) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
      throw InputError(path.string(), no, "r", "expected a positive finite radius and finite centre");
    out.push_back({engine::Vec3(x, y, z), r, no});
  }
  if (out.empty()) throw InputError(path.string(), 0, "", "no spheres in the file");
  return out;
}

}  // namespace bpmcal::calib
