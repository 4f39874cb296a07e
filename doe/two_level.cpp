#include "doe/two_level.hpp"

#include <algorithm>
#include <set>

#include "doe/factor.hpp"

namespace bpmcal::doe {

std::string word_label(Word w) {
  if (w == 0) return "I";
  std::string s;
  for (int j = 0; j < 32; ++j)
    if (w & (Word{1} << j)) s += factor_letter(j);
  return s;
}

std::string signed_word_label(const SignedWord& w) {
  std::string s = w.sign < 0 ? "-" : "";
  s += word_label(w.word);
  return s;
}

namespace {
bool shorter_first(const SignedWord& a, const SignedWord& b) {
  const int la = word_length(a.word), lb = word_length(b.word);
  if (la != lb) return la < lb;
  // Lexicographic on the letters: compare lowest differing bit; the word with it comes first.
  const Word diff = a.word ^ b.word;
  if (diff == 0) return false;
  const Word low = diff & (~diff + 1);
  return (a.word & low) != 0;
}
}  // namespace

DefiningRelation span_relation(int k, const std::vector<SignedWord>& generators) {
  DefiningRelation r;
  r.k = k;
  std::vector<SignedWord> group{{0, 1}};
  for (const auto& g : generators) {
    const std::size_t n = group.size();
    for (std::size_t i = 0; i < n; ++i) group.push_back({group[i].word ^ g.word, group[i].sign * g.sign});
  }
  for (const auto& w : group)
    if (w.word != 0) r.words.push_back(w);
  std::sort(r.words.begin(), r.words.end(), shorter_first);
  return r;
}

int resolution(const DefiningRelation& r) {
  int res = kFullResolution;
  for (const auto& w : r.words) res = std::min(res, word_length(w.word));
  return res;
}

std::vector<int> word_length_pattern(const DefiningRelation& r) {
  std::vector<int> a(static_cast<std::size_t>(r.k) + 1, 0);
  for (const auto& w : r.words) ++a[static_cast<std::size_t>(word_length(w.word))];
  return a;
}

std::string roman(int res) {
  static const char* names[] = {"0", "I", "II", "III", "IV", "V", "VI", "VII", "VIII", "IX", "X", "XI", "XII"};
  if (res == kFullResolution) return "full";
  if (res >= 0 && res <= 12) return names[res];
  return std::to_string(res);
}

AliasChain alias_chain(const DefiningRelation& r, Word effect) {
  AliasChain c;
  c.members.push_back({effect, 1});
  std::vector<SignedWord> rest;
  // effect * I = effect and I = s w, so effect = s (effect * w).
  for (const auto& w : r.words) rest.push_back({effect ^ w.word, w.sign});
  std::sort(rest.begin(), rest.end(), shorter_first);
  c.members.insert(c.members.end(), rest.begin(), rest.end());
  return c;
}

std::vector<AliasChain> alias_structure(const DefiningRelation& r) {
  std::vector<Word> effects;
  for (int i = 0; i < r.k; ++i) effects.push_back(Word{1} << i);
  for (int i = 0; i < r.k; ++i)
    for (int j = i + 1; j < r.k; ++j) effects.push_back((Word{1} << i) | (Word{1} << j));
  std::set<Word> seen;
  std::vector<AliasChain> out;
  for (Word e : effects) {
    if (seen.count(e)) continue;
    AliasChain c = alias_chain(r, e);
    for (const auto& m : c.members) seen.insert(m.word);
    out.push_back(std::move(c));
  }
  return out;
}

std::string chain_label(const AliasChain& c, int max_length) {
  std::string s;
  for (std::size_t i = 0; i < c.members.size(); ++i) {
    const auto& m = c.members[i];
    if (i > 0 && word_length(m.word) > max_length) continue;
    if (i > 0) s += " = ";
    s += signed_word_label(m);
  }
  return s;
}

DefiningRelation relation_from_runs(const std::vector<std::vector<int>>& rows, int k) {
  DefiningRelation r;
  r.k = k;
  if (rows.empty()) return r;
  const Word all = (k >= 32) ? ~Word{0} : ((Word{1} << k) - 1);
  for (Word w = 1; w != 0 && w <= all; ++w) {
    int first = 0;
    bool constant = true;
    for (std::size_t i = 0; i < rows.size() && constant; ++i) {
      int p = 1;
      for (int j = 0; j < k; ++j)
        if (w & (Word{1} << j)) p *= rows[i][static_cast<std::size_t>(j)];
      if (i == 0) first = p;
      else if (p != first) constant = false;
    }
    if (constant) r.words.push_back({w, first});
    if (w == all) break;
  }
  std::sort(r.words.begin(), r.words.end(), shorter_first);
  return r;
}

}  // namespace bpmcal::doe
