#include "engine/geometry/placement.hpp"

#include "engine/geometry/random_rotation.hpp"

namespace bpmcal::engine {

void place(const ClusterTemplate& cluster, const Pose& pose, PlacedSpheres& out) {
  const auto base = static_cast<std::uint32_t>(out.positions.size());
  const std::uint32_t inst = out.instances++;
  const Eigen::Matrix3d rot = pose.rotation.normalized().toRotationMatrix();
  for (std::size_t i = 0; i < cluster.size(); ++i) {
    out.positions.push_back(pose.position + rot * (pose.scale * cluster.positions[i]));
    out.radii.push_back(pose.scale * cluster.radii[i]);
    out.instance.push_back(inst);
  }
  for (std::size_t b = 0; b < cluster.bonds.pairs.size(); ++b) {
    const auto& p = cluster.bonds.pairs[b];
    out.bond_pairs.push_back({base + p[0], base + p[1]});
    out.bond_source.push_back(static_cast<std::uint32_t>(b));
  }
}

PlacedSpheres place_randomly_rotated(const ClusterTemplate& cluster, const std::vector<Eigen::Vector3d>& positions,
                                     double scale, Rng& rng) {
  PlacedSpheres out;
  for (const auto& x : positions) {
    Pose pose;
    pose.position = x;
    pose.rotation = random_rotation(rng);
    pose.scale = scale;
    place(cluster, pose, out);
  }
  return out;
}

ClusterTemplate centred(ClusterTemplate cluster) {
  const Eigen::Vector3d c = cluster.volume_centre();
  for (auto& x : cluster.positions) x -= c;
  return cluster;
}

}  // namespace bpmcal::engine
