#include "doe/blocking.hpp"

#include <algorithm>
#include <array>
#include <map>

#include "doe/design_error.hpp"

namespace bpmcal::doe {
namespace {

Word canonical(Word x, const std::vector<Word>& group) {
  Word best = x;
  for (Word w : group) best = std::min(best, x ^ w);
  return best;
}

}  // namespace

void block_two_level(Design& d, int blocks) {
  if (!d.relation) throw DesignError("blocking needs a regular two-level design (full or fractional factorial)");
  int b = 0;
  while ((1 << b) < blocks) ++b;
  if ((1 << b) != blocks || b < 1 || b > 3) throw DesignError("--blocks must be 2, 4 or 8, not " + std::to_string(blocks));
  if (block_count(d) != 1) throw DesignError("the design is blocked already");
  int factorial_runs = 0;
  for (auto t : d.point_type) factorial_runs += t == PointType::factorial;
  if (blocks * 2 > factorial_runs)
    throw DesignError(std::to_string(blocks) + " blocks need at least " + std::to_string(2 * blocks) +
                      " factorial runs, the design has " + std::to_string(factorial_runs));

  const int k = d.k;
  std::vector<Word> group{0};
  for (const auto& w : d.relation->words) group.push_back(w.word);
  // One representative (smallest mask) per alias chain, with how many main effects, 2FIs and
  // 3FIs the chain holds.
  std::map<Word, std::array<int, 3>> profile;
  for (Word x = 1; x < (Word{1} << k); ++x) {
    const Word c = canonical(x, group);
    auto& p = profile[c];
    const int len = word_length(x);
    if (len <= 3) ++p[static_cast<std::size_t>(len - 1)];
  }
  std::vector<Word> chains;
  for (const auto& [c, p] : profile) chains.push_back(c);
  // Highest-order chains first: the lowest order in a chain is 1 + the first nonzero profile index.
  auto low_order = [&](Word c) {
    const auto& p = profile[c];
    for (int i = 0; i < 3; ++i)
      if (p[static_cast<std::size_t>(i)] > 0) return i + 1;
    return 4;
  };
  std::stable_sort(chains.begin(), chains.end(), [&](Word a, Word c) {
    if (low_order(a) != low_order(c)) return low_order(a) > low_order(c);
    return word_length(a) > word_length(c);
  });

  std::array<int, 3> best_score{1 << 30, 0, 0};
  std::vector<Word> best_gens;
  std::vector<Word> gens;
  auto evaluate = [&]() {
    std::array<int, 3> score{0, 0, 0};
    for (int m = 1; m < (1 << b); ++m) {
      Word x = 0;
      for (int i = 0; i < b; ++i)
        if (m & (1 << i)) x ^= gens[static_cast<std::size_t>(i)];
      const Word c = canonical(x, group);
      if (c == 0) return;  // dependent generators
      for (int i = 0; i < 3; ++i) score[static_cast<std::size_t>(i)] += profile[c][static_cast<std::size_t>(i)];
    }
    if (score < best_score) { best_score = score; best_gens = gens; }
  };
  const std::size_t nc = chains.size();
  for (std::size_t i = 0; i < nc; ++i) {
    gens = {chains[i]};
    if (b == 1) { evaluate(); continue; }
    for (std::size_t j = i + 1; j < nc; ++j) {
      gens = {chains[i], chains[j]};
      if (b == 2) { evaluate(); continue; }
      for (std::size_t l = j + 1; l < nc; ++l) {
        gens = {chains[i], chains[j], chains[l]};
        evaluate();
      }
    }
  }
  if (best_gens.empty() || best_score[0] > 0)
    throw DesignError("cannot split " + std::to_string(factorial_runs) + " runs into " + std::to_string(blocks) +
                      " blocks without confounding a main effect with blocks");

  for (int i = 0; i < d.runs(); ++i) {
    if (d.point_type[static_cast<std::size_t>(i)] != PointType::factorial) continue;
    int blk = 0;
    for (int g = 0; g < b; ++g) {
      double s = 1.0;
      for (int j = 0; j < k; ++j)
        if (best_gens[static_cast<std::size_t>(g)] & (Word{1} << j)) s *= d.coded(i, j);
      if (s > 0) blk |= 1 << g;
    }
    d.block[static_cast<std::size_t>(i)] = blk + 1;
  }
  d.block_effects.clear();
  std::string label;
  for (int m = 1; m < (1 << b); ++m) {
    Word x = 0;
    for (int i = 0; i < b; ++i)
      if (m & (1 << i)) x ^= best_gens[static_cast<std::size_t>(i)];
    // Name the chain by its lowest-order member.
    Word rep = x;
    for (Word w : group)
      if (word_length(x ^ w) < word_length(rep) || (word_length(x ^ w) == word_length(rep) && (x ^ w) < rep)) rep = x ^ w;
    d.block_effects.push_back(rep);
    if (!label.empty()) label += ", ";
    label += word_label(rep);
  }
  d.notes.push_back("confounded with blocks: " + label);
}

}  // namespace bpmcal::doe
