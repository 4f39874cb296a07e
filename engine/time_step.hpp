#pragma once
// Rayleigh critical time step (the usual DEM stability estimate for Hertzian contacts, e.g.
// Li, Xu & Thornton 2005): the time a Rayleigh surface wave needs to cross a sphere,
//   dt_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766),
// minimised over every sphere (the smallest sphere of the softest material governs).
#include "engine/material.hpp"
#include "engine/spheres.hpp"

namespace bpmcal::engine {

double rayleigh_step(double radius, const Material& m);  // (s)
// Minimum over the spheres; +infinity for no spheres.
double rayleigh_critical_step(const Spheres& s, const MaterialTable& materials);

}  // namespace bpmcal::engine
