#pragma once
// Box-Behnken designs (Box & Behnken 1960, Technometrics 2, 455-475): three-level designs
// built from incomplete blocks of factors, each block run as a 2^m factorial at +-1 with the
// other factors at 0, plus centre points. No run sits at a corner of the cube.
//   k = 3, 4, 5: every pair of factors (12, 24, 40 runs);
//   k = 6: the six 3-factor blocks of Box & Behnken's table (48 runs);
//   k = 7: the seven 3-factor blocks of the Fano plane, a balanced incomplete block design in
//          which every pair meets once (56 runs).
// The designs for k = 4 and 7 are rotatable (sum x_i^4 = 3 sum x_i^2 x_j^2).
#include "doe/design.hpp"

namespace bpmcal::doe {

Design box_behnken(int k, int center);

}  // namespace bpmcal::doe
