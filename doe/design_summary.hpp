#pragma once
// What `doe design` prints and records about a design: size, point counts, blocks and, for
// regular two-level designs, the defining relation, resolution, word length pattern and the
// alias structure of main effects and two-factor interactions.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "doe/design.hpp"
#include "doe/factor.hpp"

namespace bpmcal::doe {

std::string format_design_summary(const Design& d, const std::vector<Factor>& factors);

// Stable keys: see doe/README.md ("bpmcal-doe-design-1").
nlohmann::ordered_json design_json(const Design& d, const std::vector<Factor>& factors);

// [{"letter", "name", "units", "low", "high", "scale"}, ...]: the factors block of both the
// design and the analysis documents.
nlohmann::ordered_json factors_json(const std::vector<Factor>& factors);

// "I = ABCE = ADEF = BCDF"; at most max_words words (the shortest), then a count.
std::string defining_relation_label(const DefiningRelation& r, std::size_t max_words = 63);

}  // namespace bpmcal::doe
