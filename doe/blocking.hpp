#pragma once
// Blocking of a regular two-level design in 2^b blocks by confounding b independent effects
// (and their 2^b - b - 1 products) with blocks (Montgomery 2013, ch. 7; BHH 2005, section 5.15).
//
// Each candidate block effect stands for a whole alias chain of the design. The b chains are
// chosen to minimise, lexicographically, the number of main effects, then two-factor and then
// three-factor interactions among all the chains confounded with blocks; ties go to the
// highest-order chains first, which gives the textbook choice ABC..K for two blocks of a full
// factorial (Montgomery 2013, section 7.4) and, for four blocks of a 2^4, two three-factor
// interactions whose product is a two-factor interaction (no better choice exists).
#include "doe/design.hpp"

namespace bpmcal::doe {

// Splits the factorial runs of d (which must have d.relation and one block) into `blocks` =
// 2, 4 or 8 blocks. Throws DesignError when every choice confounds a main effect with blocks.
void block_two_level(Design& d, int blocks);

}  // namespace bpmcal::doe
