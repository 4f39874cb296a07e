#include "doe/design_summary.hpp"

#include <map>
#include <optional>
#include <sstream>

#include "doe/json_number.hpp"
#include "doe/text_table.hpp"

namespace bpmcal::doe {

std::string defining_relation_label(const DefiningRelation& r, std::size_t max_words) {
  std::string s = "I";
  for (std::size_t i = 0; i < r.words.size() && i < max_words; ++i) s += " = " + signed_word_label(r.words[i]);
  if (r.words.size() > max_words) s += " = ... (" + std::to_string(r.words.size()) + " words in all, shortest shown)";
  return s;
}

std::string format_design_summary(const Design& d, const std::vector<Factor>& factors) {
  std::ostringstream os;
  std::map<std::string, int> counts;
  for (auto t : d.point_type) ++counts[point_type_name(t)];
  os << "Design: " << d.kind << ", " << d.k << " factors, " << d.runs() << " runs (";
  bool first = true;
  for (const auto& [t, c] : counts) {
    os << (first ? "" : ", ") << c << " " << t;
    first = false;
  }
  os << "), " << block_count(d) << " block" << (block_count(d) == 1 ? "" : "s") << "\n";
  os << "Factors:";
  for (std::size_t j = 0; j < factors.size(); ++j) {
    const auto& f = factors[j];
    os << (j ? ", " : " ") << factor_letter(static_cast<int>(j)) << " = " << f.name << " [" << shortest_text(f.low) << ", "
       << shortest_text(f.high) << "]" << (f.units.empty() ? "" : " " + f.units) << (f.scale == Scale::log ? " (log)" : "");
  }
  os << "\n";
  for (const auto& n : d.notes) os << "Note: " << n << "\n";
  if (d.relation) {
    const auto& r = *d.relation;
    if (r.words.empty()) {
      os << "Full factorial: no effect is aliased with another.\n";
    } else {
      const auto wlp = word_length_pattern(r);
      os << "Defining relation: " << defining_relation_label(r) << "\n";
      os << "Resolution: " << roman(resolution(r)) << "\nWord length pattern (A3, A4, ...): (";
      for (int l = 3; l <= r.k; ++l) os << (l > 3 ? ", " : "") << wlp[static_cast<std::size_t>(l)];
      os << ")\nAlias structure (main effects and two-factor interactions; aliases up to three factors shown):\n";
      for (const auto& c : alias_structure(r)) os << "  " << chain_label(c, 3) << "\n";
    }
  } else if (d.kind == "pb") {
    os << "Non-regular design: two-factor interactions are partially aliased with main effects (no defining relation).\n";
  }
  return os.str();
}

namespace {

using nlohmann::ordered_json;

ordered_json labels_json(const std::vector<SignedWord>& words) {
  auto a = ordered_json::array();
  for (const auto& w : words) a.push_back(signed_word_label(w));
  return a;
}

// Defining relation, resolution, word length pattern and alias chains; all null for a design
// without a defining relation (Plackett-Burman, LHS, CCD, ...).
void write_relation(const std::optional<DefiningRelation>& relation, ordered_json& j) {
  if (!relation) {
    for (const char* key : {"defining_relation", "resolution", "word_length_pattern", "alias_chains"}) j[key] = nullptr;
    return;
  }
  const auto& r = *relation;
  j["defining_relation"] = labels_json(r.words);
  const int res = resolution(r);
  j["resolution"] = res == kFullResolution ? ordered_json(nullptr) : ordered_json(res);
  const auto wlp = word_length_pattern(r);
  auto pattern = ordered_json::array();
  for (int l = 3; l <= r.k; ++l) pattern.push_back(wlp[static_cast<std::size_t>(l)]);
  j["word_length_pattern"] = std::move(pattern);
  auto chains = ordered_json::array();
  for (const auto& c : alias_structure(r)) chains.push_back(labels_json(c.members));
  j["alias_chains"] = std::move(chains);
}

}  // namespace

nlohmann::ordered_json factors_json(const std::vector<Factor>& factors) {
  auto a = ordered_json::array();
  for (std::size_t i = 0; i < factors.size(); ++i) {
    const auto& f = factors[i];
    a.push_back({{"letter", std::string(1, factor_letter(static_cast<int>(i)))},
                 {"name", f.name},
                 {"units", f.units},
                 {"low", json_number(f.low)},
                 {"high", json_number(f.high)},
                 {"scale", scale_name(f.scale)}});
  }
  return a;
}

nlohmann::ordered_json design_json(const Design& d, const std::vector<Factor>& factors) {
  ordered_json j;
  j["format"] = "bpmcal-doe-design-1";
  j["kind"] = d.kind;
  j["factors_count"] = d.k;
  j["runs"] = d.runs();
  j["blocks"] = block_count(d);
  j["factors"] = factors_json(factors);
  std::map<std::string, int> counts;
  for (auto t : d.point_type) ++counts[point_type_name(t)];
  auto point_counts = ordered_json::object();
  for (const auto& [t, c] : counts) point_counts[t] = c;
  j["point_counts"] = std::move(point_counts);
  j["notes"] = d.notes;
  write_relation(d.relation, j);
  auto block_effects = ordered_json::array();
  for (Word b : d.block_effects) block_effects.push_back(word_label(b));
  j["block_effects"] = std::move(block_effects);
  return j;
}

}  // namespace bpmcal::doe
