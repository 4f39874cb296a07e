// Regular two-level fractions against published defining relations, aliases and catalogues.
#include <catch2/catch.hpp>
#include <algorithm>
#include <string>

#include "doe/blocking.hpp"
#include "doe/design_error.hpp"
#include "doe/foldover.hpp"
#include "doe/fractional_factorial.hpp"

using namespace bpmcal::doe;

namespace {

std::vector<std::string> word_labels(const DefiningRelation& r) {
  std::vector<std::string> s;
  for (const auto& w : r.words) s.push_back(signed_word_label(w));
  return s;
}

std::vector<std::vector<int>> int_rows(const Design& d) {
  std::vector<std::vector<int>> rows;
  for (int i = 0; i < d.runs(); ++i) {
    std::vector<int> r;
    for (int j = 0; j < d.k; ++j) r.push_back(static_cast<int>(d.coded(i, j)));
    rows.push_back(r);
  }
  return rows;
}

bool has_chain(const std::vector<AliasChain>& s, const std::string& label) {
  for (const auto& c : s)
    if (chain_label(c, 2) == label) return true;
  return false;
}

}  // namespace

TEST_CASE("2^(6-2) injection moulding design: defining relation and aliases", "[fractional]") {
  // Montgomery, Design and Analysis of Experiments, 8th ed., Example 8.4 (Table 8.10/8.11):
  // E = ABC, F = BCD, I = ABCE = BCDF = ADEF, resolution IV.
  const auto g = parse_generators("E=ABC F=BCD", 6);
  const auto r = relation_of(6, g);
  CHECK(word_labels(r) == std::vector<std::string>{"ABCE", "ADEF", "BCDF"});
  CHECK(resolution(r) == 4);
  const auto s = alias_structure(r);
  // Main effects are aliased with three-factor interactions only.
  CHECK(chain_label(alias_chain(r, 1u), 3) == "A = BCE = DEF");
  // The seven two-factor interaction chains printed by Montgomery.
  for (const char* c : {"AB = CE", "AC = BE", "AD = EF", "AE = BC = DF", "AF = DE", "BD = CF", "BF = CD"}) {
    CAPTURE(c);
    CHECK(has_chain(s, c));
  }
  // 6 main-effect chains + 7 2FI chains.
  CHECK(s.size() == 13);
  // The runs carry exactly this relation.
  const Design d = fractional_factorial(6, g);
  CHECK(d.runs() == 16);
  CHECK(word_labels(relation_from_runs(int_rows(d), 6)) == word_labels(r));
}

TEST_CASE("columns of regular fractions are balanced and orthogonal", "[fractional]") {
  const Design d = fractional_factorial(7, parse_generators("E=ABC F=BCD G=ACD", 7));
  const Eigen::MatrixXd x = d.coded;
  CHECK((x.transpose() * x - 16.0 * Eigen::MatrixXd::Identity(7, 7)).cwiseAbs().maxCoeff() == 0.0);
  CHECK(x.colwise().sum().cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("word length patterns of published minimum-aberration designs", "[fractional]") {
  // Box, Hunter & Hunter (2005) Table 6.22 / Montgomery Table 8.14; patterns (A3, A4, ...)
  // counted by hand from the printed defining relations.
  struct Case { int k, runs; std::vector<int> a; };  // a[0] = A3
  const Case cases[] = {
      {7, 16, {0, 7, 0, 0, 0}},         // 2^(7-3)_IV: seven words of length 4
      {5, 16, {0, 0, 1}},               // 2^(5-1)_V: I = ABCDE
      {7, 8, {7, 7, 0, 0, 1}},          // 2^(7-4)_III saturated
      {8, 16, {0, 14, 0, 0, 0, 1}},     // 2^(8-4)_IV
      {6, 16, {0, 3, 0, 0}},            // 2^(6-2)_IV
      {7, 32, {0, 1, 2, 0, 0}},         // 2^(7-2)_IV: I = ABCDF = ABDEG = CEFG
  };
  for (const auto& c : cases) {
    CAPTURE(c.k, c.runs);
    const FractionalChoice ch = choose_fractional(c.k, c.runs, 0);
    const auto wlp = word_length_pattern(relation_of(c.k, ch.generators));
    CHECK(std::vector<int>(wlp.begin() + 3, wlp.end()) == c.a);
  }
}

TEST_CASE("catalogue entries are minimum aberration and have their printed resolution", "[fractional]") {
  // Independent check of the typed-in table: an exhaustive search must find no design with a
  // smaller word length pattern, and each entry's resolution must be the printed one.
  for (const auto& e : fractional_catalogue()) {
    CAPTURE(e.k, e.runs, e.generators);
    const auto r = relation_of(e.k, parse_generators(e.generators, e.k));
    CHECK(resolution(r) == e.resolution);
    const SearchResult s = minimum_aberration_search(e.k, e.runs);
    REQUIRE(s.found);
    CHECK(s.wlp == word_length_pattern(r));
  }
}

TEST_CASE("search covers sizes outside the catalogue", "[fractional]") {
  // 2^(12-7) in 32 runs: resolution IV is the best possible for 12 factors in 32 runs
  // (a resolution IV design in N runs holds at most N/2 = 16 factors).
  const SearchResult s = minimum_aberration_search(12, 32);
  REQUIRE(s.found);
  CHECK(resolution(relation_of(12, s.generators)) == 4);
  // 2^(9-4) in 32 runs: no resolution V design exists (Box, Hunter & Hunter Table 6.22).
  CHECK_FALSE(minimum_aberration_search(9, 32, 5).found);
}

TEST_CASE("choosing a fraction by resolution picks the smallest run size", "[fractional]") {
  CHECK(choose_fractional(6, 0, 4).runs == 16);
  CHECK(choose_fractional(5, 0, 5).runs == 16);
  CHECK(choose_fractional(8, 0, 5).runs == 64);
  CHECK(choose_fractional(7, 0, 3).runs == 8);
  CHECK(choose_fractional(4, 0, 5).source == "full factorial");
}

TEST_CASE("bad generators and unreachable resolutions give precise errors", "[fractional]") {
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(parse_generators("E=ABX", 6), Contains("unknown factor 'X'") && Contains("ABCDEF"));
  CHECK_THROWS_WITH(parse_generators("E=AB F=AB", 6), Contains("factors E and F aliased with each other"));
  CHECK_THROWS_WITH(parse_generators("E=A", 5), Contains("factors A and E aliased with each other"));
  CHECK_THROWS_WITH(parse_generators("E=ABC E=ABD", 6), Contains("generated twice"));
  CHECK_THROWS_WITH(parse_generators("E=ABC F=ABE", 6), Contains("uses generated factor E"));
  CHECK_THROWS_WITH(choose_fractional(7, 8, 4), Contains("resolution IV is not reachable with 7 factors in 8 runs") && Contains("16 runs reach it"));
  CHECK_THROWS_WITH(choose_fractional(9, 8, 0), Contains("need at least 16 runs"));
  CHECK_THROWS_WITH(choose_fractional(5, 12, 0), Contains("not a power of two"));
  // Signs are accepted and carried into the relation.
  const auto r = relation_of(4, parse_generators("D = -ABC", 4));
  CHECK(word_labels(r) == std::vector<std::string>{"-ABCD"});
}

TEST_CASE("full fold-over raises resolution III to IV", "[fractional][foldover]") {
  // Montgomery section 8.6.2 / BHH section 6.8: folding the 2^(7-4)_III over gives a 16-run
  // resolution IV design.
  const Design d = fractional_factorial(7, parse_generators("D=AB E=AC F=BC G=ABC", 7));
  REQUIRE(resolution(*d.relation) == 3);
  const Design f = fold_over(d, (1u << 7) - 1);
  CHECK(f.runs() == 16);
  CHECK(resolution(*f.relation) == 4);
  CHECK(f.relation->words.size() == 7);
  // The relation claimed for the combined design is what its runs carry.
  CHECK(word_labels(relation_from_runs(int_rows(f), 7)) == word_labels(*f.relation));
  CHECK(std::count(f.block.begin(), f.block.end(), 2) == 8);
}

TEST_CASE("single-factor fold-over de-aliases that factor and its interactions", "[fractional][foldover]") {
  const Design d = fractional_factorial(7, parse_generators("D=AB E=AC F=BC G=ABC", 7));
  const Word D = 1u << 3;
  const Design f = fold_over(d, D);
  CHECK(word_labels(relation_from_runs(int_rows(f), 7)) == word_labels(*f.relation));
  for (const auto& w : f.relation->words) CHECK((w.word & D) == 0);
  // D is now aliased with no two-factor interaction, and DX with no other 2FI.
  const auto cd = alias_chain(*f.relation, D);
  for (std::size_t i = 1; i < cd.members.size(); ++i) CHECK(word_length(cd.members[i].word) >= 3);
  for (int j = 0; j < 7; ++j) {
    if (j == 3) continue;
    const auto c = alias_chain(*f.relation, D | (1u << j));
    for (std::size_t i = 1; i < c.members.size(); ++i) CHECK(word_length(c.members[i].word) >= 3);
  }
}

TEST_CASE("blocking confounds the textbook effects with blocks", "[fractional][blocking]") {
  // Montgomery section 7.4: 2^3 in two blocks confounds ABC; 2^4 in two blocks, ABCD.
  Design d3 = full_factorial(3);
  block_two_level(d3, 2);
  REQUIRE(d3.block_effects.size() == 1);
  CHECK(word_label(d3.block_effects[0]) == "ABC");
  Design d4 = full_factorial(4);
  block_two_level(d4, 2);
  CHECK(word_label(d4.block_effects[0]) == "ABCD");
  // 2^5 in 4 blocks: no main effect or two-factor interaction confounded, blocks of 8, and each
  // block effect is constant within every block.
  Design d5 = full_factorial(5);
  block_two_level(d5, 4);
  REQUIRE(d5.block_effects.size() == 3);
  for (Word w : d5.block_effects) {
    CHECK(word_length(w) >= 3);
    for (int b = 1; b <= 4; ++b) {
      int count = 0;
      double sign = 0;
      for (int i = 0; i < d5.runs(); ++i) {
        if (d5.block[static_cast<std::size_t>(i)] != b) continue;
        ++count;
        double s = 1;
        for (int j = 0; j < 5; ++j)
          if (w & (1u << j)) s *= d5.coded(i, j);
        if (sign == 0) sign = s;
        CHECK(s == sign);
      }
      CHECK(count == 8);
    }
  }
  Design small = full_factorial(2);
  CHECK_THROWS_AS(block_two_level(small, 4), DesignError);
}
