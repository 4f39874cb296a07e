#pragma once
// What `doe design` prints and records about a design: size, point counts, blocks and, for
// regular two-level designs, the defining relation, resolution, word length pattern and the
// alias structure of main effects and two-factor interactions.
#include <string>
#include <vector>

#include "doe/design.hpp"
#include "doe/factor.hpp"
#include "doe/json_writer.hpp"

namespace bpmcal::doe {

std::string format_design_summary(const Design& d, const std::vector<Factor>& factors);

// Stable keys: see doe/README.md ("bpmcal-doe-design-1").
void write_design_json(const Design& d, const std::vector<Factor>& factors, JsonWriter& w);

// "I = ABCE = ADEF = BCDF"; at most max_words words (the shortest), then a count.
std::string defining_relation_label(const DefiningRelation& r, std::size_t max_words = 63);

}  // namespace bpmcal::doe
