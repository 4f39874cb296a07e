#pragma once
// Fold-over of a regular two-level design (Box, Hunter & Hunter 2005, section 6.8; Montgomery
// 2013, section 8.6): the factorial runs are repeated with the signs of a set F of factors
// reversed. A defining word w keeps its sign in the new runs exactly when |w & F| is even, so
// the combined design's defining relation is the subgroup of such words:
//   full fold-over (F = all factors): only even-length words survive, so a resolution III
//     design becomes resolution IV (main effects clear of two-factor interactions);
//   single-factor fold-over (F = {X}): the words containing X vanish, so X and all its
//     two-factor interactions are de-aliased.
// The fold-over runs form new blocks (original block b becomes b + number of blocks), the usual
// practice when the second fraction is run later.
#include "doe/design.hpp"

namespace bpmcal::doe {

// flip: bitmask of the factors whose signs are reversed (all factors for a full fold-over).
// Centre points of the original are not repeated. Requires d.relation.
Design fold_over(const Design& d, Word flip);

}  // namespace bpmcal::doe
