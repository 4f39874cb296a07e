#pragma once
// A numeric command-line option that is checked where it is parsed: a value that is not a
// number, not finite or outside its physical range stops the command before any work with
// "--kn: expected a positive finite stiffness (N/m3), found -1e12" (an InputError, exit 2).
// Without it an out-of-range value fell through a "use it only when > 0" test and the run went
// on with the default, as if the option had not been given.
#include <CLI/CLI.hpp>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <type_traits>

#include "calibration/util/input_error.hpp"

namespace bpmcal::cli {

// The accepted interval and how the message names it ("a positive finite stiffness (N/m3)").
struct NumberRule {
  double low = -std::numeric_limits<double>::infinity();
  bool low_inclusive = true;
  double high = std::numeric_limits<double>::infinity();
  bool high_inclusive = true;
  std::string expected;

  bool accepts(double v) const {
    if (!std::isfinite(v)) return false;
    const bool above = low_inclusive ? v >= low : v > low;
    const bool below = high_inclusive ? v <= high : v < high;
    return above && below;
  }
};

inline NumberRule positive(const std::string& what) {
  return {0.0, false, std::numeric_limits<double>::infinity(), false, "a positive finite " + what};
}
inline NumberRule at_least(double low, const std::string& what) {
  return {low, true, std::numeric_limits<double>::infinity(), false, what};
}
inline NumberRule open_interval(double low, double high, const std::string& what) {
  return {low, false, high, false, what};
}

namespace detail {

// Parses the whole of `text` as T; false for trailing characters, overflow or an empty string.
template <typename T>
bool parse_number(const std::string& text, T& v) {
  if constexpr (std::is_integral_v<T>) {
    const char* end = text.data() + text.size();
    const auto [p, ec] = std::from_chars(text.data(), end, v);
    return ec == std::errc() && p == end && !text.empty();
  } else {
    char* end = nullptr;
    errno = 0;
    v = std::strtod(text.c_str(), &end);
    return !text.empty() && end == text.c_str() + text.size() && errno != ERANGE;
  }
}

}  // namespace detail

// Binds `name` ("--kn" or "-n,--kn") to `target`; the target keeps its default unless the option
// is given, and a given value is stored only after `rule` accepted it.
template <typename T>
CLI::Option* add_checked_option(CLI::App* app, const std::string& name, T& target, const NumberRule& rule,
                                const std::string& help) {
  const std::string key = name.substr(name.find_last_of(',') == std::string::npos ? 0 : name.find_last_of(',') + 1);
  return app
      ->add_option_function<std::string>(
          name,
          [&target, rule, key](const std::string& text) {
            T v{};
            if (!detail::parse_number(text, v) || !rule.accepts(static_cast<double>(v)))
              throw InputError("", 0, key, "expected " + rule.expected + ", found " + text);
            target = v;
          },
          help)
      ->type_name(std::is_integral_v<T> ? "INT" : "NUMBER");
}

}  // namespace bpmcal::cli
