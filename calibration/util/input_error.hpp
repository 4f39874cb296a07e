#pragma once
// The error channel of the parsing, I/O and command-line edge (STYLE.md: three channels).
// Its message is one line: "FILE:LINE: KEY: what was expected, what was found".
#include <stdexcept>
#include <string>

namespace bpmcal {

class InputError : public std::runtime_error {
public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}

  // file may be empty (command-line input); line <= 0 means "no line"; key may be empty.
  InputError(const std::string& file, long line, const std::string& key, const std::string& what)
      : std::runtime_error(format(file, line, key, what)) {}

private:
  static std::string format(const std::string& file, long line, const std::string& key,
                            const std::string& what) {
    std::string s;
    if (!file.empty()) {
      s += file;
      if (line > 0) s += ":" + std::to_string(line);
      s += ": ";
    }
    if (!key.empty()) s += key + ": ";
    return s + what;
  }
};

}  // namespace bpmcal
