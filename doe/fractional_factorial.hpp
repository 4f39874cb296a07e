#pragma once
// Regular two-level fractional factorials 2^(k-p): from user generators ("E=ABC F=-BCD"), from
// the built-in minimum-aberration catalogue, or from a search where the catalogue has no entry.
//
// Construction (Box, Hunter & Hunter 2005, section 6.6): the k - p basic factors (those that no
// generator defines) form a full 2^(k-p) factorial in standard (Yates) order, the first basic
// factor alternating fastest; each generated factor is the signed product of basic columns.
// Generator X = s*W contributes the defining word s*XW; the defining relation is the group they
// span (two_level.hpp).
//
// Search: minimum aberration (Fries & Hunter 1980) over all sets of p distinct interaction
// columns of the basic factors, depth-first with two exact reductions:
//  * a partial set's word length pattern is a component-wise lower bound of any completion's,
//    so a branch whose partial pattern is already lexicographically >= the best is cut;
//  * permuting basic factors maps a design to an isomorphic one with the same pattern, so the
//    first chosen column (candidates ordered heaviest first) can be the canonical column of its
//    weight (the lowest letters).
// It is exhaustive for every k <= 11 in 8..128 runs in well under a second; beyond that a node
// budget stops it with the best design found so far (reported as such).
#include <cstdint>
#include <string>
#include <vector>

#include "doe/design.hpp"
#include "doe/two_level.hpp"

namespace bpmcal::doe {

struct Generator {
  int target = 0;  // factor index defined by this generator
  Word word = 0;   // product of basic factors (bitmask over all k factors)
  int sign = 1;
};

// Parses "E=ABC F=-BCD" (separators: spaces, commas, semicolons; spaces around '=' allowed)
// for k factors lettered A, B, ... Throws DesignError: a letter naming no factor, a target
// defined twice or used on a right-hand side, and any words that alias two main effects with
// each other or a main effect with nothing (defining words of length <= 2).
std::vector<Generator> parse_generators(const std::string& text, int k);

std::string generator_label(const Generator& g);
std::string generators_label(const std::vector<Generator>& g);

// Defining relation spanned by the generators' words (throws DesignError on words of length
// <= 2, naming the factors made aliased).
DefiningRelation relation_of(int k, const std::vector<Generator>& g);

// The 2^(k-p) runs in standard order, kind "fractional" (or "full" when p = 0).
Design fractional_factorial(int k, const std::vector<Generator>& g);

// Catalogue entry for k factors in `runs` runs, empty when there is none.
struct CatalogueEntry {
  int k;
  int runs;
  const char* generators;  // as typed in the source table
  int resolution;          // as printed in the source table
};
const std::vector<CatalogueEntry>& fractional_catalogue();
const CatalogueEntry* find_catalogue_entry(int k, int runs);

struct SearchResult {
  std::vector<Generator> generators;
  std::vector<int> wlp;   // word length pattern A_0..A_k
  long long nodes = 0;    // search tree nodes visited
  bool found = false;     // false: no design meets min_resolution (within the budget)
  bool complete = true;   // false: the node budget ran out; the best design found is returned
};

// Minimum-aberration generators for k factors in runs = 2^(k-p) runs among designs with
// resolution >= min_resolution (0: any).
// The work budget (defining words formed; about 1e8 per second) bounds the time for k > 11,
// where the search is no longer exhaustive in a second; every k <= 11 in 8..128 runs
// completes within a few million.
SearchResult minimum_aberration_search(int k, int runs, int min_resolution = 0, long long work_budget = 100000000);

struct FractionalChoice {
  std::vector<Generator> generators;
  std::string source;  // "catalogue", "search", "generators", "full factorial"
  int runs = 0;
  int resolution = 0;
};

// Picks a design: with runs > 0, the minimum-aberration fraction in that many runs (DesignError
// when `min_resolution` is not reachable there, naming the best); with runs == 0, the smallest
// power of two whose minimum-aberration fraction reaches `min_resolution`.
FractionalChoice choose_fractional(int k, int runs, int min_resolution);

// Two-level full factorial 2^k in standard order (kind "full").
Design full_factorial(int k);

// General full factorial with levels[j] >= 2 equally spaced levels in [-1, 1] per factor,
// first factor changing fastest (kind "general").
Design general_full_factorial(const std::vector<int>& levels);

}  // namespace bpmcal::doe
