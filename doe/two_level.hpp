#pragma once
// Words, defining relations and alias structure of regular two-level designs.
//
// An effect of a two-level design with k factors is a word: a bitmask over the factors (bit j
// set = factor j takes part; letters A, B, ..., skipping I). Multiplying two effects' columns
// multiplies their words, i.e. XORs the masks (A*A = I for +-1 columns). A regular fraction
// 2^(k-p) is fixed by its defining relation, the group of 2^p - 1 words w with sign s for which
// the product of w's columns equals s in every run. Two effects are aliased when their words
// differ by a word of the relation (Box, Hunter & Hunter 2005, ch. 6; Montgomery 2013, ch. 8).
//   resolution             = length of the shortest word
//   word length pattern    = (A_3, A_4, ..., A_k), A_l = number of words of length l
//   minimum aberration     = lexicographically smallest word length pattern
//                            (Fries & Hunter 1980)
#include <cstdint>
#include <string>
#include <vector>

namespace bpmcal::doe {

using Word = std::uint32_t;

struct SignedWord {
  Word word = 0;
  int sign = 1;  // +1 or -1
};

inline int word_length(Word w) { return __builtin_popcount(w); }

// "ABC" for bits 0..2, "I" for the empty word.
std::string word_label(Word w);
// "-ABC" / "ABC".
std::string signed_word_label(const SignedWord& w);

// Resolution of a full factorial (no defining words).
constexpr int kFullResolution = 99;

struct DefiningRelation {
  int k = 0;                      // number of factors
  std::vector<SignedWord> words;  // all 2^p - 1 non-identity words, shortest first
};

// The group spanned by `generators` (each a defining word with its sign), identity excluded,
// sorted by length then by the letters.
DefiningRelation span_relation(int k, const std::vector<SignedWord>& generators);

int resolution(const DefiningRelation& r);  // kFullResolution when there are no words
// A_l for l = 0..k (entries 0..2 are zero in any valid fraction).
std::vector<int> word_length_pattern(const DefiningRelation& r);
std::string roman(int resolution);  // "III", "IV", ...; "full" for kFullResolution

// The alias chain of an effect: the effect first (sign +1), then every word equal to it (with
// the sign of the equality, effect = sign * member), shortest first.
struct AliasChain {
  std::vector<SignedWord> members;
};

AliasChain alias_chain(const DefiningRelation& r, Word effect);

// Chains of all main effects and two-factor interactions, each chain listed once (anchored at
// its first effect in the order A, B, ..., AB, AC, ...).
std::vector<AliasChain> alias_structure(const DefiningRelation& r);

// "AB = CE = -DF" showing members of length <= max_length.
std::string chain_label(const AliasChain& c, int max_length);

// Words w (with sign) for which the product of w's columns is constant over the rows of a
// +-1 matrix: the defining relation read off the runs themselves (k <= 20). Used to check a
// constructed design and for designs whose runs come from elsewhere (fold-overs, files).
DefiningRelation relation_from_runs(const std::vector<std::vector<int>>& rows, int k);

}  // namespace bpmcal::doe
