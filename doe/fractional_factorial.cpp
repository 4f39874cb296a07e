#include "doe/fractional_factorial.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "doe/design_error.hpp"
#include "doe/factor.hpp"

namespace bpmcal::doe {
namespace {

std::string letters_of(int k) {
  std::string s;
  for (int j = 0; j < k; ++j) s += factor_letter(j);
  return s;
}


int log2_exact(int runs) {
  if (runs < 1) return -1;
  int n = 0;
  while ((1 << n) < runs) ++n;
  return (1 << n) == runs ? n : -1;
}

// Rejects defining words of length <= 2 with a message naming the factors they alias.
void check_short_words(const DefiningRelation& r) {
  for (const auto& w : r.words) {
    const int len = word_length(w.word);
    if (len == 1)
      throw DesignError("generators make main effect " + word_label(w.word) +
                        " aliased with the mean (defining word " + signed_word_label(w) + ")");
    if (len == 2) {
      const std::string lab = word_label(w.word);
      throw DesignError("generators make factors " + lab.substr(0, 1) + " and " + lab.substr(1, 1) +
                        " aliased with each other (defining word I = " + signed_word_label(w) + ")");
    }
  }
}

}  // namespace

std::vector<Generator> parse_generators(const std::string& text, int k) {
  // Normalise: drop spaces around '=' and after a sign, then split on separators.
  std::string t;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      std::size_t j = i;
      while (j < text.size() && std::isspace(static_cast<unsigned char>(text[j]))) ++j;
      const char prev = t.empty() ? ' ' : t.back();
      const char next = j < text.size() ? text[j] : ' ';
      if (prev == '=' || next == '=' || prev == '-' || prev == '+') { i = j - 1; continue; }
      t += ' ';
      i = j - 1;
      continue;
    }
    t += (c == ',' || c == ';') ? ' ' : c;
  }
  std::vector<std::string> tokens;
  std::size_t pos = 0;
  while (pos < t.size()) {
    while (pos < t.size() && t[pos] == ' ') ++pos;
    std::size_t end = pos;
    while (end < t.size() && t[end] != ' ') ++end;
    if (end > pos) tokens.push_back(t.substr(pos, end - pos));
    pos = end;
  }
  if (tokens.empty()) throw DesignError("no generators given (expected e.g. \"E=ABC F=BCD\")");

  auto letter_index = [&](char c, const std::string& tok) {
    const int idx = factor_index(static_cast<char>(std::toupper(static_cast<unsigned char>(c))));
    if (idx < 0 || idx >= k)
      throw DesignError("generator '" + tok + "' names unknown factor '" + std::string(1, c) +
                        "' (the " + std::to_string(k) + " factors are " + letters_of(k) + ")");
    return idx;
  };

  std::vector<Generator> gens;
  Word targets = 0;
  for (const auto& tok : tokens) {
    const auto eq = tok.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 >= tok.size())
      throw DesignError("generator '" + tok + "' is not of the form X=WORD (e.g. E=ABC)");
    std::string lhs = tok.substr(0, eq), rhs = tok.substr(eq + 1);
    int sign = 1;
    if (lhs.size() == 2 && (lhs[0] == '-' || lhs[0] == '+')) { sign *= lhs[0] == '-' ? -1 : 1; lhs = lhs.substr(1); }
    if (!rhs.empty() && (rhs[0] == '-' || rhs[0] == '+')) { sign *= rhs[0] == '-' ? -1 : 1; rhs = rhs.substr(1); }
    if (lhs.size() != 1 || rhs.empty())
      throw DesignError("generator '" + tok + "' is not of the form X=WORD (e.g. E=ABC)");
    Generator g;
    g.target = letter_index(lhs[0], tok);
    g.sign = sign;
    for (char c : rhs) {
      const int idx = letter_index(c, tok);
      const Word bit = Word{1} << idx;
      if (g.word & bit) throw DesignError("generator '" + tok + "' repeats factor " + std::string(1, factor_letter(idx)));
      g.word |= bit;
    }
    if (g.word & (Word{1} << g.target))
      throw DesignError("generator '" + tok + "' uses " + std::string(1, factor_letter(g.target)) + " on both sides");
    if (targets & (Word{1} << g.target))
      throw DesignError("factor " + std::string(1, factor_letter(g.target)) + " is generated twice");
    targets |= Word{1} << g.target;
    gens.push_back(g);
  }
  for (const auto& g : gens)
    if (g.word & targets)
      throw DesignError("generator '" + generator_label(g) + "' uses generated factor " +
                        word_label(g.word & targets) + "; right-hand sides may use only basic factors");
  if (static_cast<int>(gens.size()) >= k)
    throw DesignError("too many generators for " + std::to_string(k) + " factors");
  relation_of(k, gens);  // throws on words that alias main effects
  return gens;
}

std::string generator_label(const Generator& g) {
  return std::string(1, factor_letter(g.target)) + "=" + (g.sign < 0 ? "-" : "") + word_label(g.word);
}

std::string generators_label(const std::vector<Generator>& g) {
  std::string s;
  for (const auto& x : g) {
    if (!s.empty()) s += ' ';
    s += generator_label(x);
  }
  return s;
}

DefiningRelation relation_of(int k, const std::vector<Generator>& g) {
  std::vector<SignedWord> words;
  for (const auto& x : g) words.push_back({x.word | (Word{1} << x.target), x.sign});
  DefiningRelation r = span_relation(k, words);
  check_short_words(r);
  return r;
}

Design fractional_factorial(int k, const std::vector<Generator>& g) {
  Word targets = 0;
  for (const auto& x : g) targets |= Word{1} << x.target;
  std::vector<int> basic;
  for (int j = 0; j < k; ++j)
    if (!(targets & (Word{1} << j))) basic.push_back(j);
  const int n = static_cast<int>(basic.size());
  if (n > 24) throw DesignError("too many runs");
  const int runs = 1 << n;
  Eigen::MatrixXd m(runs, k);
  for (int i = 0; i < runs; ++i) {
    for (int b = 0; b < n; ++b) m(i, basic[static_cast<std::size_t>(b)]) = ((i >> b) & 1) ? 1.0 : -1.0;
    for (const auto& x : g) {
      double v = x.sign;
      for (int j = 0; j < k; ++j)
        if (x.word & (Word{1} << j)) v *= m(i, j);
      m(i, x.target) = v;
    }
  }
  Design d = make_design(g.empty() ? "full" : "fractional", std::move(m), PointType::factorial);
  d.relation = relation_of(k, g);
  if (!g.empty()) d.notes.push_back("generators: " + generators_label(g));
  return d;
}

Design full_factorial(int k) {
  if (k < 1 || k > 20) throw DesignError("a 2^k full factorial needs 1 <= k <= 20 factors");
  return fractional_factorial(k, {});
}

Design general_full_factorial(const std::vector<int>& levels) {
  long long runs = 1;
  for (int l : levels) {
    if (l < 2) throw DesignError("every factor of a general full factorial needs >= 2 levels");
    runs *= l;
    if (runs > 1000000) throw DesignError("general full factorial would exceed 10^6 runs");
  }
  const int k = static_cast<int>(levels.size());
  Eigen::MatrixXd m(runs, k);
  for (long long i = 0; i < runs; ++i) {
    long long rest = i;
    for (int j = 0; j < k; ++j) {
      const int l = levels[static_cast<std::size_t>(j)];
      const long long level = rest % l;
      rest /= l;
      m(i, j) = -1.0 + 2.0 * static_cast<double>(level) / (l - 1);
    }
  }
  bool two_level = std::all_of(levels.begin(), levels.end(), [](int l) { return l == 2; });
  Design d = make_design(two_level ? "full" : "general", std::move(m), PointType::factorial);
  if (two_level) d.relation = DefiningRelation{k, {}};
  return d;
}

// Box, Hunter & Hunter (2005), Table 6.22, and Montgomery (2013), Table 8.14: the
// minimum-aberration fractions as printed there (Franklin 1984 lists the same designs).
const std::vector<CatalogueEntry>& fractional_catalogue() {
  static const std::vector<CatalogueEntry> table = {
      {3, 4, "C=AB", 3},
      {4, 8, "D=ABC", 4},
      {5, 8, "D=AB E=AC", 3},
      {5, 16, "E=ABCD", 5},
      {6, 8, "D=AB E=AC F=BC", 3},
      {6, 16, "E=ABC F=BCD", 4},
      {6, 32, "F=ABCDE", 6},
      {7, 8, "D=AB E=AC F=BC G=ABC", 3},
      {7, 16, "E=ABC F=BCD G=ACD", 4},
      {7, 32, "F=ABCD G=ABDE", 4},
      {7, 64, "G=ABCDEF", 7},
      {8, 16, "E=BCD F=ACD G=ABC H=ABD", 4},
      {8, 32, "F=ABC G=ABD H=BCDE", 4},
      {8, 64, "G=ABCD H=ABEF", 5},
      {8, 128, "H=ABCDEFG", 8},
      {9, 16, "E=ABC F=BCD G=ACD H=ABD J=ABCD", 3},
      {9, 32, "F=BCDE G=ACDE H=ABDE J=ABCE", 4},
      {9, 64, "G=ABCD H=ACEF J=CDEF", 4},
      {9, 128, "H=ACDFG J=BCEFG", 6},
      {10, 16, "E=ABC F=BCD G=ACD H=ABD J=ABCD K=AB", 3},
      {10, 32, "F=ABCD G=ABCE H=ABDE J=ACDE K=BCDE", 4},
      {10, 64, "G=BCDF H=ACDF J=ABDE K=ABCE", 4},
      {10, 128, "H=ABCG J=BCDE K=ACDF", 5},
      {11, 16, "E=ABC F=BCD G=ACD H=ABD J=ABCD K=AB L=AC", 3},
      {11, 32, "F=ABC G=BCD H=CDE J=ACD K=ADE L=BDE", 4},
      {11, 64, "G=CDE H=ABCD J=ABF K=BDEF L=ADEF", 4},
      {11, 128, "H=ABCG J=BCDE K=ACDF L=ABCDEFG", 5},
  };
  return table;
}

const CatalogueEntry* find_catalogue_entry(int k, int runs) {
  for (const auto& e : fractional_catalogue())
    if (e.k == k && e.runs == runs) return &e;
  return nullptr;
}

namespace {

struct Searcher {
  int k, n, p, min_res;
  std::vector<Word> candidates;  // basic-factor columns, heaviest first
  std::vector<int> best_wlp;     // empty until a design is found
  std::vector<int> best_choice;
  std::vector<int> choice;
  long long nodes = 0;
  long long work = 0;    // words formed: the cost of a node grows with the group it extends
  long long budget = 0;
  bool stopped = false;

  // -1: a < b, 0: equal, 1: a > b (lexicographic from length 3 up)
  static int compare(const std::vector<int>& a, const std::vector<int>& b) {
    for (std::size_t l = 0; l < a.size(); ++l) {
      if (a[l] < b[l]) return -1;
      if (a[l] > b[l]) return 1;
    }
    return 0;
  }

  void recurse(std::size_t start, const std::vector<Word>& group, const std::vector<int>& wlp) {
    const int depth = static_cast<int>(choice.size());
    if (depth == p) {
      if (best_wlp.empty() || compare(wlp, best_wlp) < 0) {
        best_wlp = wlp;
        best_choice = choice;
      }
      return;
    }
    for (std::size_t c = start; c < candidates.size(); ++c) {
      if (depth == 0) {
        // Only the canonical (lowest-letter) column of each weight may come first.
        const int w = word_length(candidates[c]);
        if (candidates[c] != (Word{1} << w) - 1) continue;
      }
      if (candidates.size() - c < static_cast<std::size_t>(p - depth)) break;
      if (work >= budget) { stopped = true; return; }
      ++nodes;
      work += static_cast<long long>(group.size());
      const Word g = candidates[c] | (Word{1} << (n + depth));
      std::vector<Word> next = group;
      std::vector<int> w2 = wlp;
      bool ok = true;
      for (Word x : group) {
        const Word y = x ^ g;
        const int len = word_length(y);
        if (len < min_res) { ok = false; break; }
        ++w2[static_cast<std::size_t>(len)];
        next.push_back(y);
      }
      if (!ok) continue;
      if (!best_wlp.empty() && compare(w2, best_wlp) >= 0) continue;
      choice.push_back(static_cast<int>(c));
      recurse(c + 1, next, w2);
      choice.pop_back();
    }
  }
};

}  // namespace

SearchResult minimum_aberration_search(int k, int runs, int min_resolution, long long work_budget) {
  const int n = log2_exact(runs);
  if (n < 0) throw DesignError("a regular two-level fraction needs a power-of-two number of runs, not " + std::to_string(runs));
  if (n > k) throw DesignError(std::to_string(runs) + " runs exceed the 2^" + std::to_string(k) + " full factorial");
  if (k > 24) throw DesignError("at most 24 factors in a two-level fraction");
  const int p = k - n;
  if (k > (1 << n) - 1)
    throw DesignError(std::to_string(k) + " factors do not fit a two-level fraction in " + std::to_string(runs) +
                      " runs (at most " + std::to_string(runs - 1) + " factors)");
  Searcher s{k, n, p, std::max(min_resolution, 0), {}, {}, {}, {}, 0, 0, work_budget, false};
  for (Word m = 1; m < (Word{1} << n); ++m)
    if (word_length(m) >= 2) s.candidates.push_back(m);
  std::stable_sort(s.candidates.begin(), s.candidates.end(),
                   [](Word a, Word b) { return word_length(a) > word_length(b); });
  SearchResult out;
  std::vector<int> wlp(static_cast<std::size_t>(k) + 1, 0);
  if (p == 0) {
    out.found = true;
    out.wlp = wlp;
    return out;
  }
  s.recurse(0, {0}, wlp);
  out.nodes = s.nodes;
  out.complete = !s.stopped;
  if (s.best_wlp.empty()) return out;
  out.found = true;
  out.wlp = s.best_wlp;
  for (int i = 0; i < p; ++i)
    out.generators.push_back({n + i, s.candidates[static_cast<std::size_t>(s.best_choice[static_cast<std::size_t>(i)])], 1});
  return out;
}

FractionalChoice choose_fractional(int k, int runs, int min_resolution) {
  if (k < 2 || k > 24) throw DesignError("a two-level fraction needs 2..24 factors, not " + std::to_string(k));
  int min_runs = 1;
  while (min_runs < k + 1) min_runs *= 2;
  auto pick = [&](int r) {
    FractionalChoice c;
    c.runs = r;
    if (r == (1 << k)) {
      c.source = "full factorial";
      c.resolution = kFullResolution;
      return c;
    }
    if (const CatalogueEntry* e = find_catalogue_entry(k, r)) {
      c.generators = parse_generators(e->generators, k);
      c.source = "catalogue";
    } else {
      SearchResult s = minimum_aberration_search(k, r, 0);
      c.generators = s.generators;
      c.source = s.complete ? "search" : "search (stopped at its node budget: best found, minimum aberration not proven)";
    }
    c.resolution = resolution(relation_of(k, c.generators));
    return c;
  };
  if (runs > 0) {
    const int n = log2_exact(runs);
    if (n < 0) throw DesignError("--runs " + std::to_string(runs) + " is not a power of two, as a regular two-level fraction needs");
    if (runs < min_runs)
      throw DesignError(std::to_string(k) + " factors need at least " + std::to_string(min_runs) +
                        " runs in a two-level fraction, not " + std::to_string(runs));
    if (n > k) throw DesignError(std::to_string(runs) + " runs exceed the " + std::to_string(1 << k) + "-run full factorial of " + std::to_string(k) + " factors");
    FractionalChoice c = pick(runs);
    if (c.resolution < min_resolution) {
      std::string hint;
      for (int r = runs * 2; r <= (1 << k); r *= 2)
        if (pick(r).resolution >= min_resolution) { hint = "; " + std::to_string(r) + " runs reach it"; break; }
      throw DesignError("resolution " + roman(min_resolution) + " is not reachable with " + std::to_string(k) +
                        " factors in " + std::to_string(runs) + " runs: the best (minimum aberration) is " +
                        roman(c.resolution) + hint);
    }
    return c;
  }
  if (min_resolution <= 0) throw DesignError("a fractional design needs --runs, --resolution or --generators");
  for (int r = min_runs; r <= (1 << k); r *= 2) {
    FractionalChoice c = pick(r);
    if (c.resolution >= min_resolution) return c;
  }
  return pick(1 << k);
}

}  // namespace bpmcal::doe
