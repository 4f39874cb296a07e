#pragma once
// Second-order response surface analysis (Myers, Montgomery & Anderson-Cook 2016, ch. 6).
// With the fitted model y = b0 + x'b + x'Bx (B symmetric, B_jj = beta_jj, B_ij = beta_ij / 2):
//   stationary point     x_s = -B^-1 b / 2,   y_s = b0 + x_s'b / 2
//   canonical form       y = y_s + sum lambda_i w_i^2,  w = M'(x - x_s), B = M diag(lambda) M'
// All lambda < 0: maximum; all > 0: minimum; mixed signs: saddle; a lambda near 0 (relative
// to the largest) a ridge.
#include <Eigen/Dense>
#include <optional>
#include <string>

#include "doe/linear_model.hpp"

namespace bpmcal::doe {

struct CanonicalAnalysis {
  Eigen::VectorXd b;             // linear coefficients
  Eigen::MatrixXd B;             // symmetric matrix of second-order coefficients
  Eigen::VectorXd stationary;    // coded units
  double predicted = 0;          // response at the stationary point
  Eigen::VectorXd eigenvalues;   // ascending
  Eigen::MatrixXd eigenvectors;  // columns
  std::string nature;            // "maximum", "minimum", "saddle point", "ridge"
  bool inside_region = false;    // max |x_s| <= region radius (1 by default)
};

// Empty when the fit lacks a linear or square term of some factor (no full second-order model).
std::optional<CanonicalAnalysis> canonical_analysis(const LinearFit& f, int k, double region = 1.0);

}  // namespace bpmcal::doe
