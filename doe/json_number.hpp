#pragma once
// doe/ writes its doubles as they are into nlohmann::ordered_json: dump() prints a text that
// reads back to the same double (Grisu2; the shortest for nearly every value) and null for NaN
// and infinities. Only -0 is folded into 0, so that a coded level or an effect that comes out as
// -0 prints as 0.
#include <vector>

#include <nlohmann/json.hpp>

namespace bpmcal::doe {

inline double json_number(double v) { return v == 0.0 ? 0.0 : v; }

template <class Range>
nlohmann::ordered_json json_numbers(const Range& values) {
  auto a = nlohmann::ordered_json::array();
  for (double v : values) a.push_back(json_number(v));
  return a;
}

}  // namespace bpmcal::doe
