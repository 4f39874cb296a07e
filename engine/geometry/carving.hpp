#pragma once
// Carving (thesis 3.2.1 vii–viii): the spheres of a packing whose centres lie inside a placed
// selection space.
#include <Eigen/Core>
#include <vector>

#include "engine/geometry/pose.hpp"
#include "engine/geometry/shape.hpp"

namespace bpmcal::engine {

// Indices (ascending) of the centres x inside `shape` placed by `pose`.
std::vector<std::size_t> carve(const std::vector<Eigen::Vector3d>& x, const Shape& shape, const Pose& pose);

// World-frame bounding box of a placed shape (the 8 corners of its local box, transformed).
Aabb placed_bounds(const Shape& shape, const Pose& pose);

}  // namespace bpmcal::engine
