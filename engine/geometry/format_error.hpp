#pragma once
// The engine's I/O edge (STL, cluster and sphere files) reports malformed input with this
// exception; its message is one line, "FILE:LINE: what was expected, what was found". The
// calibration layer turns it into bpmcal::InputError. Inside the physics nothing throws it.
#include <stdexcept>
#include <string>

namespace bpmcal::engine {

class FormatError : public std::runtime_error {
public:
  explicit FormatError(const std::string& message) : std::runtime_error(message) {}
  // line <= 0 means "no line".
  FormatError(const std::string& file, long line, const std::string& what)
      : std::runtime_error(format(file, line, what)) {}

private:
  static std::string format(const std::string& file, long line, const std::string& what) {
    std::string s = file;
    if (line > 0) {
      s += ':';  // separate appends: GCC 12 -O2 warns falsely on ":" + to_string (PR 105329)
      s += std::to_string(line);
    }
    s += ": ";
    s += what;
    return s;
  }
};

}  // namespace bpmcal::engine
