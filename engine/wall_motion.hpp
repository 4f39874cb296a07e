#pragma once
// Prescribed rigid translation of a wall: fixed, constant velocity, or a programme given as
// piecewise-linear velocity or displacement against time. Displacement is always evaluated in
// closed form from t, never integrated step by step, so it carries no round-off drift.
#include <Eigen/Core>
#include <vector>

namespace bpmcal::engine {

struct WallMotion {
  enum class Kind { fixed, constant_velocity, velocity_program, displacement_program };
  Kind kind = Kind::fixed;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // constant_velocity (m/s)
  // Programme knots: times (s, strictly increasing) and values (m/s or m). Before the first knot
  // the first value holds, after the last the last value holds (a velocity programme keeps
  // moving at its last velocity, a displacement programme stops).
  std::vector<double> times;
  std::vector<Eigen::Vector3d> values;

  Eigen::Vector3d displacement(double t) const;  // from the start position (m)
  Eigen::Vector3d velocity_at(double t) const;   // (m/s)
};

}  // namespace bpmcal::engine
