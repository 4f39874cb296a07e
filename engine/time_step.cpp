#include "engine/time_step.hpp"

#include <cmath>
#include <limits>

namespace bpmcal::engine {

double rayleigh_step(double radius, const Material& m) {
  constexpr double pi = 3.14159265358979323846;
  return pi * radius * std::sqrt(m.density / m.shear_modulus) / (0.1631 * m.poisson + 0.8766);
}

double rayleigh_critical_step(const Spheres& s, const MaterialTable& materials) {
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < s.size(); ++k)
    dt = std::min(dt, rayleigh_step(s.radius[k], materials.material(s.material[k])));
  return dt;
}

}  // namespace bpmcal::engine
