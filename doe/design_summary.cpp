#include "doe/design_summary.hpp"

#include <map>
#include <sstream>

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
    os << (j ? ", " : " ") << factor_letter(static_cast<int>(j)) << " = " << f.name << " [" << JsonWriter::number(f.low) << ", "
       << JsonWriter::number(f.high) << "]" << (f.units.empty() ? "" : " " + f.units) << (f.scale == Scale::log ? " (log)" : "");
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

void write_design_json(const Design& d, const std::vector<Factor>& factors, JsonWriter& w) {
  w.begin_object();
  w.field("format", "bpmcal-doe-design-1");
  w.field("kind", d.kind).field("factors_count", d.k).field("runs", d.runs()).field("blocks", block_count(d));
  w.key("factors").begin_array();
  for (std::size_t j = 0; j < factors.size(); ++j) {
    const auto& f = factors[j];
    w.begin_object().field("letter", std::string(1, factor_letter(static_cast<int>(j)))).field("name", f.name);
    w.field("units", f.units).field("low", f.low).field("high", f.high).field("scale", scale_name(f.scale)).end_object();
  }
  w.end_array();
  std::map<std::string, int> counts;
  for (auto t : d.point_type) ++counts[point_type_name(t)];
  w.key("point_counts").begin_object();
  for (const auto& [t, c] : counts) w.field(t, c);
  w.end_object();
  w.key("notes").begin_array();
  for (const auto& n : d.notes) w.value(n);
  w.end_array();
  if (d.relation) {
    const auto& r = *d.relation;
    w.key("defining_relation").begin_array(true);
    for (const auto& x : r.words) w.value(signed_word_label(x));
    w.end_array();
    const int res = resolution(r);
    if (res == kFullResolution) w.key("resolution").null();
    else w.field("resolution", res);
    const auto wlp = word_length_pattern(r);
    w.key("word_length_pattern").begin_array(true);
    for (int l = 3; l <= r.k; ++l) w.value(wlp[static_cast<std::size_t>(l)]);
    w.end_array();
    w.key("alias_chains").begin_array();
    for (const auto& c : alias_structure(r)) {
      w.begin_array(true);
      for (const auto& m : c.members) w.value(signed_word_label(m));
      w.end_array();
    }
    w.end_array();
  } else {
    w.key("defining_relation").null();
    w.key("resolution").null();
    w.key("word_length_pattern").null();
    w.key("alias_chains").null();
  }
  w.key("block_effects").begin_array(true);
  for (Word b : d.block_effects) w.value(word_label(b));
  w.end_array();
  w.end_object();
}

}  // namespace bpmcal::doe
