#include "app/runners/geometry_specs.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "calibration/util/input_error.hpp"
#include "engine/geometry/analytic_shapes.hpp"
#include "engine/geometry/format_error.hpp"
#include "engine/geometry/mesh_shape.hpp"
#include "engine/geometry/shape_meshing.hpp"
#include "engine/geometry/stl_io.hpp"

namespace bpmcal::calib {

std::vector<double> parse_numbers(const std::string& text, int count, const std::string& key) {
  std::vector<double> out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = text.find(',', pos);
    const std::string item = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0' || !std::isfinite(v))
      throw InputError("", 0, key, "'" + item + "' in '" + text + "' is not a number");
    out.push_back(v);
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  if (count >= 0 && static_cast<int>(out.size()) != count)
    throw InputError("", 0, key, "expected " + std::to_string(count) + " comma-separated numbers in '" + text +
                                     "', found " + std::to_string(out.size()));
  return out;
}

namespace {
std::pair<std::string, std::string> split_kind(const std::string& spec) {
  const auto colon = spec.find(':');
  if (colon == std::string::npos) return {spec, ""};
  return {spec.substr(0, colon), spec.substr(colon + 1)};
}
void require_positive(const std::vector<double>& v, const std::string& key, const std::string& spec) {
  for (double x : v)
    if (!(x > 0.0)) throw InputError("", 0, key, "sizes in '" + spec + "' must be > 0");
}
}  // namespace

engine::Container parse_container(const std::string& spec, const std::string& key) {
  const auto [kind, args] = split_kind(spec);
  engine::Container c;
  if (kind == "cylinder") {
    const auto v = parse_numbers(args, 2, key);
    require_positive(v, key, spec);
    c.kind = engine::Container::Kind::cylinder;
    c.radius = v[0];
    c.height = v[1];
  } else if (kind == "box") {
    const auto v = parse_numbers(args, 3, key);
    require_positive(v, key, spec);
    c.kind = engine::Container::Kind::box;
    c.half_extents = 0.5 * Eigen::Vector3d(v[0], v[1], v[2]);
  } else {
    throw InputError("", 0, key, "expected cylinder:RADIUS,HEIGHT or box:LX,LY,LZ (metres), got '" + spec + "'");
  }
  return c;
}

engine::SizeMode parse_size_mode(const std::string& spec, const std::string& key) {
  const auto v = parse_numbers(spec, 5, key);
  return {engine::TruncatedNormal{v[0], v[1], v[2], v[3]}, v[4]};
}

ShapeSpec parse_shape(const std::string& spec, const std::string& key) {
  ShapeSpec s;
  const auto [kind, args] = split_kind(spec);
  const int level = 5, segments = 256;  // tessellations for export only (STL output)
  if (kind == "sphere") {
    const auto v = parse_numbers(args, 1, key);
    require_positive(v, key, spec);
    s.shape = std::make_unique<engine::SphereShape>(v[0]);
    s.mesh = engine::sphere_mesh(v[0], level);
  } else if (kind == "ellipsoid") {
    const auto v = parse_numbers(args, 3, key);
    require_positive(v, key, spec);
    s.shape = std::make_unique<engine::EllipsoidShape>(Eigen::Vector3d(v[0], v[1], v[2]));
    s.mesh = engine::ellipsoid_mesh({v[0], v[1], v[2]}, level);
  } else if (kind == "box") {
    const auto v = parse_numbers(args, 3, key);
    require_positive(v, key, spec);
    s.shape = std::make_unique<engine::BoxShape>(0.5 * Eigen::Vector3d(v[0], v[1], v[2]));
    s.mesh = engine::box_mesh(0.5 * Eigen::Vector3d(v[0], v[1], v[2]), 1);
  } else if (kind == "cylinder") {
    const auto v = parse_numbers(args, 2, key);
    require_positive(v, key, spec);
    s.shape = std::make_unique<engine::CylinderShape>(v[0], v[1]);
    s.mesh = engine::cylinder_mesh(v[0], v[1], segments);
  } else if (spec.size() > 4 && (spec.ends_with(".stl") || spec.ends_with(".STL"))) {
    try {
      s.mesh = engine::read_closed_stl(spec);
    } catch (const engine::FormatError& e) {
      throw InputError(e.what());
    }
    s.shape = std::make_unique<engine::MeshShape>(s.mesh);
  } else {
    throw InputError("", 0, key,
                     "expected sphere:R, ellipsoid:A,B,C, box:LX,LY,LZ, cylinder:R,H or a path ending in .stl, got '" +
                         spec + "'");
  }
  s.description = s.shape->describe();
  return s;
}

Eigen::Quaterniond parse_quaternion(const std::string& spec, const std::string& key) {
  const auto v = parse_numbers(spec, 4, key);
  Eigen::Quaterniond q(v[0], v[1], v[2], v[3]);
  if (!(q.norm() > 1e-12)) throw InputError("", 0, key, "the quaternion '" + spec + "' has zero length");
  return q.normalized();
}

}  // namespace bpmcal::calib
