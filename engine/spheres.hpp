#pragma once
// The particle store: one array per quantity (structure of arrays), so that every stage streams
// only the fields it touches. SI units throughout. Indices are stable for the life of a World;
// `id` is the user-facing identity written to output files.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products on Vec3
#include <cstdint>
#include <vector>

namespace bpmcal::engine {

using Vec3 = Eigen::Vector3d;

struct Spheres {
  std::vector<Vec3> x;       // centre position (m)
  std::vector<Vec3> v;       // velocity (m/s)
  std::vector<Vec3> w;       // angular velocity (rad/s)
  std::vector<Vec3> f;       // force accumulated this step (N)
  std::vector<Vec3> t;       // torque accumulated this step (N m)
  std::vector<double> radius;       // physical radius (m)
  std::vector<double> mass;         // (kg)
  std::vector<double> inertia;      // moment of inertia of a solid sphere, 2/5 m r^2 (kg m^2)
  std::vector<double> inv_mass;     // 1/mass, 0 for a fixed sphere (1/kg)
  std::vector<double> inv_inertia;  // 1/inertia, 0 for a fixed sphere (1/(kg m^2))
  std::vector<std::uint32_t> material;  // index into the material table
  std::vector<std::uint64_t> id;        // user-facing id, unique within a World

  std::size_t size() const { return x.size(); }

  // Appends a solid sphere of `density` (kg/m^3) and returns its index.
  std::size_t add(const Vec3& position, double r, double density, std::uint32_t material_index,
                  std::uint64_t user_id) {
    constexpr double pi = 3.14159265358979323846;
    const double m = density * 4.0 / 3.0 * pi * r * r * r;
    const double i = 0.4 * m * r * r;
    x.push_back(position);
    v.push_back(Vec3::Zero());
    w.push_back(Vec3::Zero());
    f.push_back(Vec3::Zero());
    t.push_back(Vec3::Zero());
    radius.push_back(r);
    mass.push_back(m);
    inertia.push_back(i);
    inv_mass.push_back(1.0 / m);
    inv_inertia.push_back(1.0 / i);
    material.push_back(material_index);
    id.push_back(user_id);
    return x.size() - 1;
  }
};

}  // namespace bpmcal::engine
