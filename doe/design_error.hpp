#pragma once
// The one exception doe/ throws: a request that cannot be met (a generator naming an unknown
// factor, a resolution not reachable in the requested runs, too few runs for a model). Its
// message is one line that says what was asked and why it cannot be done; the CLI prefixes the
// option or file it came from.
#include <stdexcept>
#include <string>

namespace bpmcal::doe {

class DesignError : public std::invalid_argument {
public:
  explicit DesignError(const std::string& what) : std::invalid_argument(what) {}
};

}  // namespace bpmcal::doe
