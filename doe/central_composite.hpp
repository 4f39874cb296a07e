#pragma once
// Central composite designs (Box & Wilson 1951; Myers, Montgomery & Anderson-Cook 2016, ch. 7).
//
// F factorial points (2^k, or for k >= 5 the smallest resolution V fraction, which keeps every
// second-order term estimable), 2k axial points at distance alpha on each axis, n0 centre
// points. Coded so that the factorial cube is at +-1 (circumscribed, CCC) or, for the
// inscribed design (CCI), the whole design divided by alpha so that the axial points sit at
// +-1. Face-centred (CCF) is alpha = 1.
//   rotatable alpha  = F^(1/4)                                  (Box & Hunter 1957)
//   orthogonal alpha = [ (sqrt(N F) - F) / 2 ]^(1/2),  N = F + 2k + n0
// the latter making the centred squared columns mutually orthogonal:
//   sum (x_i^2 - m)(x_j^2 - m) = F - (F + 2 alpha^2)^2 / N = 0.
#include "doe/design.hpp"

namespace bpmcal::doe {

enum class CcdVariant { circumscribed, inscribed, face_centred };
enum class CcdAlpha { rotatable, orthogonal };

struct CcdOptions {
  CcdVariant variant = CcdVariant::circumscribed;
  CcdAlpha alpha = CcdAlpha::rotatable;
  int center = 4;           // centre points n0
  int factorial_runs = 0;   // 0: full 2^k for k <= 4, smallest resolution V fraction above
};

double ccd_alpha(int factorial_points, int k, int center, CcdAlpha a);

Design central_composite(int k, const CcdOptions& o);

}  // namespace bpmcal::doe
