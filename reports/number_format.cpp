#include "reports/number_format.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <system_error>

namespace bpmcal::reports {
namespace {

std::string trim_fraction(std::string s) {
  const auto dot = s.find('.');
  if (dot != std::string::npos) {
    const auto last = s.find_last_not_of('0');
    s.erase(last == dot ? dot : last + 1);
  }
  if (s == "-0") s = "0";
  return s;
}

}  // namespace

std::string format_fixed(double value, int decimals) {
  if (!std::isfinite(value)) return format_significant(value, 3);
  char buf[400];
  const auto res = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::fixed,
                                 std::clamp(decimals, 0, 17));
  if (res.ec != std::errc{}) return "?";
  return trim_fraction(std::string(buf, res.ptr));
}

std::string format_px(double px) { return format_fixed(px, 2); }

std::string format_significant(double value, int significant) {
  if (std::isnan(value)) return "\xE2\x80\x93";
  if (std::isinf(value)) return value > 0 ? "\xE2\x88\x9E" : "\xE2\x88\x92\xE2\x88\x9E";
  if (value == 0.0) return "0";
  significant = std::clamp(significant, 1, 17);
  const double mag = std::abs(value);
  char buf[400];
  if (mag >= 1e-4 && mag < 1e6) {
    // Digits after the point so that `significant` digits are shown in total.
    const int exponent = static_cast<int>(std::floor(std::log10(mag)));
    const int decimals = std::max(0, significant - 1 - exponent);
    const auto res =
        std::to_chars(buf, buf + sizeof buf, value, std::chars_format::fixed, decimals);
    return trim_fraction(std::string(buf, res.ptr));
  }
  const auto res = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::scientific,
                                 significant - 1);
  std::string s(buf, res.ptr);
  // Trim zeros in the mantissa only: "1.500e+09" -> "1.5e+09".
  const auto e = s.find('e');
  return trim_fraction(s.substr(0, e)) + s.substr(e);
}

}  // namespace bpmcal::reports
