#pragma once
// STL read and write, ASCII and binary. STL stores 32-bit floats and a triangle soup; reading
// welds vertices by exact float equality (shared vertices are written identically by every
// exporter), so that a closed surface comes back as a closed indexed mesh.
#include <filesystem>
#include <string>

#include "engine/geometry/triangle_mesh.hpp"

namespace bpmcal::engine {

// x rounded to the nearest float, as STL stores it. Out of line on purpose: GCC 12's SLP
// vectoriser at -O2 was seen to drop a static_cast<double>(static_cast<float>(x)) round trip
// written inline over Eigen vectors.
double float_precision(double x);

// Reads ASCII or binary STL (binary when the size is exactly 84 + 50 n for the n in the
// header, else ASCII when it starts with "solid"). Throws FormatError naming the file and line.
TriangleMesh read_stl(const std::filesystem::path& path);
// read_stl, then the closedness check; a mesh that is not closed throws FormatError
// "FILE: mesh is not closed: ...". A closed mesh with inward-facing triangles is flipped.
TriangleMesh read_closed_stl(const std::filesystem::path& path);

// The STL text/bytes of a mesh; `name` goes into the solid line or the 80-byte header. The
// facet normal is the unit normal of the (float) triangle. Both are deterministic.
std::string stl_ascii(const TriangleMesh& mesh, const std::string& name);
std::string stl_binary(const TriangleMesh& mesh, const std::string& header);

}  // namespace bpmcal::engine
