#include "doe/central_composite.hpp"

#include <cmath>

#include "doe/design_error.hpp"
#include "doe/fractional_factorial.hpp"

namespace bpmcal::doe {

double ccd_alpha(int F, int k, int center, CcdAlpha a) {
  if (a == CcdAlpha::rotatable) return std::pow(static_cast<double>(F), 0.25);
  const double N = F + 2.0 * k + center;
  return std::sqrt((std::sqrt(N * F) - F) / 2.0);
}

Design central_composite(int k, const CcdOptions& o) {
  if (k < 2) throw DesignError("a central composite design needs at least 2 factors");
  if (o.center < 0) throw DesignError("number of centre points must be >= 0");
  Design cube;
  if (o.factorial_runs > 0) {
    FractionalChoice c = choose_fractional(k, o.factorial_runs, 5);
    cube = fractional_factorial(k, c.generators);
  } else if (k <= 4) {
    cube = full_factorial(k);
  } else {
    FractionalChoice c = choose_fractional(k, 0, 5);
    cube = fractional_factorial(k, c.generators);
  }
  const int F = cube.runs();
  double alpha = o.variant == CcdVariant::face_centred ? 1.0 : ccd_alpha(F, k, o.center, o.alpha);
  Design d = make_design("ccd", cube.coded, PointType::factorial);
  Eigen::MatrixXd axial = Eigen::MatrixXd::Zero(2 * k, k);
  for (int j = 0; j < k; ++j) {
    axial(2 * j, j) = -alpha;
    axial(2 * j + 1, j) = alpha;
  }
  append_runs(d, axial, PointType::axial, 1);
  append_runs(d, Eigen::MatrixXd::Zero(o.center, k), PointType::center, 1);
  if (o.variant == CcdVariant::inscribed) d.coded /= alpha;
  const char* v = o.variant == CcdVariant::circumscribed ? "circumscribed"
                  : o.variant == CcdVariant::inscribed ? "inscribed" : "face-centred";
  d.notes.push_back(std::string("central composite, ") + v + ", alpha = " + std::to_string(alpha) +
                    (o.variant == CcdVariant::face_centred ? "" : (o.alpha == CcdAlpha::rotatable ? " (rotatable)" : " (orthogonal)")) +
                    ", factorial points = " + std::to_string(F) +
                    (cube.kind == "fractional" ? " (" + cube.notes.front() + ")" : ""));
  return d;
}

}  // namespace bpmcal::doe
