#include "doe/foldover.hpp"

#include <algorithm>

#include "doe/design_error.hpp"

namespace bpmcal::doe {

Design fold_over(const Design& d, Word flip) {
  if (!d.relation) throw DesignError("fold-over needs a regular two-level design (full or fractional factorial)");
  if (flip == 0) throw DesignError("fold-over needs at least one factor to reverse");
  const int nb = block_count(d);
  Design out = d;
  for (int i = 0; i < d.runs(); ++i) {
    if (d.point_type[static_cast<std::size_t>(i)] != PointType::factorial) continue;
    Eigen::RowVectorXd row = d.coded.row(i);
    for (int j = 0; j < d.k; ++j)
      if (flip & (Word{1} << j)) row(j) = -row(j);
    append_runs(out, row, PointType::factorial, d.block[static_cast<std::size_t>(i)] + nb);
  }
  DefiningRelation r;
  r.k = d.relation->k;
  for (const auto& w : d.relation->words)
    if (word_length(w.word & flip) % 2 == 0) r.words.push_back(w);
  out.relation = r;
  const Word all = (Word{1} << d.k) - 1;
  out.notes.push_back(flip == all ? "full fold-over (all signs reversed) in new blocks"
                                  : "fold-over on " + word_label(flip) + " in new blocks");
  return out;
}

}  // namespace bpmcal::doe
