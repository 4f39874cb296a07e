#include "calibration/protocols/cluster_source.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "calibration/util/path_check.hpp"
#include "calibration/util/input_error.hpp"
#include "engine/geometry/cluster_io.hpp"
#include "engine/geometry/format_error.hpp"
#include "engine/geometry/radius_growth_packing.hpp"
#include "engine/geometry/size_distribution.hpp"

namespace bpmcal::calib {

using engine::Vec3;

namespace {

// The thesis format starts (after blank or '#' lines) with a line holding one integer.
bool looks_like_thesis_cluster(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') continue;
    std::istringstream is(line);
    long n = 0;
    std::string rest;
    return static_cast<bool>(is >> n) && !(is >> rest);
  }
  return false;
}

// A cluster's spheres must lie within 1e9 smallest diameters of one another, as a scene's must
// (scene.cpp): the SPB and bed protocols order and grid them in cells of a few radii
// (engine/spatial_order.cpp), and a sphere 5e68 m out ended `bpmcal spb` in "cannot create
// std::vector larger than max_size()", naming no file. Non-finite or non-positive values are left
// to validate_template's own message. The sphere farthest from the per-axis median is named.
void check_reach(const std::filesystem::path& path, const ClusterTemplate& c) {
  if (c.size() < 2) return;
  double rmin = std::numeric_limits<double>::infinity();
  Vec3 lo = Vec3::Constant(rmin), hi = -lo, median;
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (!(c.radii[k] > 0.0) || !c.positions[k].allFinite()) return;
    rmin = std::min(rmin, c.radii[k]);
    lo = lo.cwiseMin(c.positions[k]);
    hi = hi.cwiseMax(c.positions[k]);
  }
  const double reach = 2e9 * rmin;
  if ((hi - lo).maxCoeff() <= reach) return;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> v;
    for (const Vec3& x : c.positions) v.push_back(x[a]);
    std::nth_element(v.begin(), v.begin() + static_cast<long>((v.size() - 1) / 2), v.end());
    median[a] = v[(v.size() - 1) / 2];
  }
  std::size_t far = 0;
  for (std::size_t k = 1; k < c.size(); ++k)
    if ((c.positions[k] - median).cwiseAbs().maxCoeff() > (c.positions[far] - median).cwiseAbs().maxCoeff()) far = k;
  std::ostringstream e;
  e.precision(4);
  e << "sphere " << far + 1 << " lies " << (c.positions[far] - median).cwiseAbs().maxCoeff()
    << " m from the others: a cluster's spheres must lie within 1e9 smallest diameters (" << reach
    << " m) of one another";
  throw InputError(path.string(), 0, "", e.str());
}

}  // namespace

ClusterTemplate read_cluster_template(const std::filesystem::path& path, double r_nominal) {
  if (std::string why; !io::path_is(path, io::PathKind::file, why))
    throw InputError(path.string(), 0, "", "cannot open the cluster file" + why);
  ClusterTemplate c;
  try {
    if (path.extension() == ".h5")
      c = engine::read_cluster_h5(path);
    else if (looks_like_thesis_cluster(path))
      c = engine::read_thesis_cluster(path, r_nominal);
    else
      c = engine::read_xyzr(path);
  } catch (const engine::FormatError& e) {
    throw InputError(e.what());
  }
  check_reach(path, c);
  c.name = path.stem().string();  // the bonds a file holds come along (the protocol forms its own)
  return c;
}

ClusterTemplate generated_rock(const GeneratedRockParams& p) {
  engine::PackingOptions po;
  po.container.kind = engine::Container::Kind::box;
  // A box a few sphere sizes larger than the ellipsoid, so that the carved surface lies in
  // the bulk of the packing rather than against the box walls.
  po.container.half_extents = p.semi_axes + Vec3::Constant(3.0 * p.unit);
  Rng rng(p.seed);
  const auto dist = engine::thesis_bimodal(p.unit);
  const auto radii = engine::sample_radii_for_volume(dist, p.fraction * po.container.volume(), rng);
  const auto pack = engine::pack_radius_growth(radii, po, rng);
  ClusterTemplate t;
  t.name = "generated-rock";
  for (std::size_t k = 0; k < pack.positions.size(); ++k) {
    const Vec3 q = pack.positions[k].cwiseQuotient(p.semi_axes);
    if (q.squaredNorm() <= 1.0) {  // centre inside the selection space (thesis 3.2.1 viii)
      t.positions.push_back(pack.positions[k]);
      t.radii.push_back(pack.radii[k]);
    }
  }
  t.envelope_volume = 4.0 / 3.0 * std::numbers::pi * p.semi_axes.prod();  // the selection space
  return t;
}

ClusterTemplate fcc_ball(double r, double ball_radius) {
  ClusterTemplate t;
  t.name = "fcc-ball";
  const double a = 2.0 * std::sqrt(2.0) * r;  // cubic cell edge: nearest neighbours at a/sqrt(2) = 2r
  const int m = static_cast<int>(std::ceil(ball_radius / a)) + 1;
  const Vec3 basis[4] = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  for (int i = -m; i <= m; ++i)
    for (int j = -m; j <= m; ++j)
      for (int k = -m; k <= m; ++k)
        for (const Vec3& b : basis) {
          const Vec3 c = a * (Vec3(i, j, k) + b);
          if (c.norm() <= ball_radius) {
            t.positions.push_back(c);
            t.radii.push_back(r);
          }
        }
  return t;
}

}  // namespace bpmcal::calib
