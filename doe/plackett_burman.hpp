#pragma once
// Plackett-Burman screening designs (Plackett & Burman 1946, Biometrika 33, 305-325).
//
// For N with N - 1 = q a prime, q = 3 (mod 4), the design is Paley's construction: the first
// row is the quadratic-residue sequence chi(0..q-1) with chi(0) = +1 (which reproduces the
// rows printed by Plackett & Burman for N = 8, 12, 20, 24), each further row is the previous
// one shifted cyclically right by one, and a last row of minus signs completes N runs. Twice a
// supported N is obtained by Sylvester doubling [[H, H], [H, -H]]. Supported: 4, 8, 12, 16,
// 20, 24, 32, 40, 44, 48, 60, 64, 68, 72, 80, 84, 88, 96, ... The columns are orthogonal
// (X'X = N I); in the non-power-of-two sizes every two-factor interaction is partially aliased
// with the main effects of the other factors (correlation +-1/3 in N = 12).
#include "doe/design.hpp"

namespace bpmcal::doe {

bool plackett_burman_supported(int runs);

// First k columns of the N-run design (k <= N - 1), kind "pb". runs == 0: smallest supported
// N >= k + 1.
Design plackett_burman(int k, int runs = 0);

}  // namespace bpmcal::doe
