#include "calibration/util/number_text.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace bpmcal::calib {

std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == 0.0) return "0";  // also folds -0 into 0
  // 15 significant digits in general format take at most 22 characters; checked all the same,
  // so that a failed conversion can never hand back the buffer's unwritten bytes.
  std::array<char, 64> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::general, 15);
  if (ec != std::errc()) return format_significant(v, 15);
  return std::string(buf.data(), end);
}

std::string format_fixed(double v, int decimals) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  // Room for the longest fixed text: sign, 309 integer digits of DBL_MAX, point, decimals. A
  // fixed-size buffer let to_chars fail on large values (1e308), and its untouched zero bytes
  // were then printed as ~128 NULs.
  // From 1e15 on, a double has no digits after the point and those past the 17th before it
  // are noise: the general form ("1e+308") says the same in a readable width.
  if (std::abs(v) >= 1e15) return format_number(v);
  decimals = std::max(decimals, 0);
  std::string s(static_cast<std::size_t>(std::numeric_limits<double>::max_exponent10 + 4 + decimals), '\0');
  const auto [end, ec] = std::to_chars(s.data(), s.data() + s.size(), v, std::chars_format::fixed, decimals);
  if (ec != std::errc()) return format_number(v);
  s.resize(static_cast<std::size_t>(end - s.data()));
  if (s.find_first_not_of("-0.") == std::string::npos && s.front() == '-') s.erase(0, 1);  // "-0.00"
  return s;
}

std::string format_significant(double v, int digits) {
  char b[64];  // %.17g needs at most 24 characters
  std::snprintf(b, sizeof b, "%.*g", std::clamp(digits, 1, 17), v);
  return b;
}

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::optional<double> parse_number(std::string_view cell, bool decimal_comma) {
  std::string_view t = trim(cell);
  if (t.empty()) return std::nullopt;
  std::string tmp;
  if (decimal_comma && t.find(',') != std::string_view::npos) {
    if (t.find(',') != t.rfind(',') || t.find('.') != std::string_view::npos) return std::nullopt;
    tmp.assign(t);
    tmp[tmp.find(',')] = '.';
    t = tmp;
  }
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  double v = 0.0;
  auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || ptr != t.data() + t.size()) return std::nullopt;
  return v;
}

}  // namespace bpmcal::calib
