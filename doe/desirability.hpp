#pragma once
// Derringer-Suich desirability (Derringer & Suich 1980, J. Quality Technology 12, 214-219).
// Individual desirabilities d in [0, 1]:
//   maximize: 0 below L, ((y - L)/(T - L))^s between, 1 above T
//   minimize: 1 below T, ((U - y)/(U - T))^s between, 0 above U
//   target:   ((y - L)/(T - L))^s on [L, T], ((U - y)/(U - T))^t on [T, U], 0 outside
// Overall D = (prod d_i^r_i)^(1 / sum r_i), r_i the importance of response i.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace bpmcal::doe {

enum class Goal { maximize, minimize, target };

struct DesirabilitySpec {
  std::string response;
  Goal goal = Goal::maximize;
  double low = 0, target = 1, high = 1;  // L, T, U (response units); unused ones ignored
  double s = 1, t = 1;                   // shape exponents below / above the target
  double importance = 1;                 // r_i
};

double desirability(const DesirabilitySpec& spec, double y);
double overall_desirability(const std::vector<DesirabilitySpec>& specs, const std::vector<double>& y);

struct DesirabilityOptimum {
  Eigen::VectorXd x;       // coded point
  std::vector<double> y;   // predicted responses there
  std::vector<double> d;   // individual desirabilities
  double D = 0;
};

// Maximises D(models(x)) over the box [-radius, radius]^k: a grid start (5 levels per factor
// for k <= 6, seeded random starts above) refined by a compass (pattern) search; deterministic.
DesirabilityOptimum maximize_desirability(const std::vector<DesirabilitySpec>& specs,
                                          const std::vector<std::function<double(const Eigen::VectorXd&)>>& models,
                                          int k, double radius, std::uint64_t seed);

}  // namespace bpmcal::doe
