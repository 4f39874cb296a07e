#include "calibration/protocols/cylinder_protocol.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "engine/geometry/radius_growth_packing.hpp"
#include "engine/geometry/size_distribution.hpp"

namespace bpmcal::calib {

std::string validate(const CylinderSpec& s) {
  std::ostringstream os;
  if (!(s.diameter > 0.0) || !(s.height > 0.0)) os << "cylinder diameter and height must be positive (m)";
  else if (!(s.unit > 0.0) || 6.0 * s.unit >= std::min(s.diameter, s.height))
    os << "cylinder unit = " << s.unit << " m: the coarse spheres (radius up to 3 units) must fit the cylinder";
  else if (!(s.fraction > 0.1 && s.fraction < 0.7)) os << "cylinder fraction = " << s.fraction << ": must be in (0.1, 0.7)";
  return os.str();
}

ClusterTemplate cylinder_bed(const CylinderSpec& s) {
  engine::PackingOptions po;
  po.container.kind = engine::Container::Kind::cylinder;
  po.container.radius = 0.5 * s.diameter;
  po.container.height = s.height;
  Rng rng(s.seed);
  const auto radii = engine::sample_radii_for_volume(engine::thesis_bimodal(s.unit), s.fraction * po.container.volume(), rng);
  const auto pack = engine::pack_radius_growth(radii, po, rng);
  ClusterTemplate t;
  std::ostringstream name;
  name << "cylinder-D" << 1e3 * s.diameter << "-H" << 1e3 * s.height;
  t.name = name.str();
  t.positions = pack.positions;
  t.radii = pack.radii;
  t.envelope_volume = po.container.volume();  // the spheres fill the container
  return t;
}

SpbPlacement cylinder_placement(const CylinderSpec& s, std::uint64_t strength_seed) {
  SpbPlacement p;
  if (s.loading == CylinderSpec::Loading::diametral)
    p.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * std::numbers::pi, Eigen::Vector3d::UnitX()));
  p.strength_seed = strength_seed;
  return p;
}

SpbResult run_cylinder_test(const CylinderSpec& s, const SpbMaterial& m, const SpbOptions& o,
                            std::uint64_t strength_seed, bool keep_state) {
  return run_spb_test(cylinder_bed(s), m, o, cylinder_placement(s, strength_seed), keep_state);
}

}  // namespace bpmcal::calib
