#include "doe/text_table.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace bpmcal::doe {

std::string TextTable::str() const {
  std::vector<std::size_t> w(headers_.size(), 0);
  for (std::size_t j = 0; j < headers_.size(); ++j) w[j] = headers_[j].size();
  for (const auto& r : rows_)
    for (std::size_t j = 0; j < r.size() && j < w.size(); ++j) w[j] = std::max(w[j], r[j].size());
  std::string s;
  auto line = [&](const std::vector<std::string>& r) {
    std::string l;
    for (std::size_t j = 0; j < w.size(); ++j) {
      const std::string c = j < r.size() ? r[j] : "";
      const std::string pad(w[j] - std::min(w[j], c.size()), ' ');
      if (j > 0) l += "  ";
      l += j == 0 ? c + pad : pad + c;
    }
    while (!l.empty() && l.back() == ' ') l.pop_back();
    s += l + "\n";
  };
  line(headers_);
  std::size_t total = 0;
  for (std::size_t x : w) total += x;
  s += std::string(total + 2 * (w.size() - 1), '-') + "\n";
  for (const auto& r : rows_) line(r);
  return s;
}

std::string fmt(double v, int digits) {
  if (std::isnan(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string shortest_text(double v) {
  if (!std::isfinite(v)) return "null";
  if (v == 0.0) return "0";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string fmt_p(double p) {
  if (std::isnan(p)) return "";
  if (p < 1e-4) return "<0.0001";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", p);
  return buf;
}

}  // namespace bpmcal::doe
