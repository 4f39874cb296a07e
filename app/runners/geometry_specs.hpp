#pragma once
// Parsing of the compact geometry specs the `pack`, `cluster` and `shape` commands take on the
// command line, e.g. "cylinder:0.03,0.06", "ellipsoid:1,0.7,0.5", "rock.stl",
// "2,0.5,1,3,0.85" (a size mode). Errors are InputError naming the option and what was expected.
#include <memory>
#include <string>
#include <vector>

#include "engine/geometry/container.hpp"
#include "engine/geometry/pose.hpp"
#include "engine/geometry/shape.hpp"
#include "engine/geometry/size_distribution.hpp"
#include "engine/geometry/triangle_mesh.hpp"

namespace bpmcal::calib {

// Comma-separated finite numbers; `count` of them exactly (or any number when count < 0).
std::vector<double> parse_numbers(const std::string& text, int count, const std::string& key);

// "cylinder:RADIUS,HEIGHT" or "box:LX,LY,LZ" (full edge lengths), metres.
engine::Container parse_container(const std::string& spec, const std::string& key);

// "MEAN,SD,LO,HI,VOLUME_FRACTION" in units of the nominal radius.
engine::SizeMode parse_size_mode(const std::string& spec, const std::string& key);

// A selection space: "sphere:R", "ellipsoid:A,B,C" (semi-axes), "box:LX,LY,LZ" (edges),
// "cylinder:R,H", or a path to an STL file (which must be closed). Units are the shape's own;
// the cluster command scales it.
struct ShapeSpec {
  std::unique_ptr<engine::Shape> shape;
  engine::TriangleMesh mesh;  // a closed mesh of the shape (the STL itself, or a tessellation)
  std::string description;
};
ShapeSpec parse_shape(const std::string& spec, const std::string& key);

// "W,X,Y,Z" unit quaternion (normalised; zero is rejected).
Eigen::Quaterniond parse_quaternion(const std::string& spec, const std::string& key);

}  // namespace bpmcal::calib
