#pragma once
// Column-aligned terminal tables: first column left-aligned, the others right-aligned.
#include <string>
#include <vector>

namespace bpmcal::doe {

class TextTable {
public:
  explicit TextTable(std::vector<std::string> headers) : headers_(std::move(headers)) {}
  void add_row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  std::string str() const;

private:
  std::vector<std::string> headers_;
  std::vector<std::vector<std::string>> rows_;
};

// %.{digits}g, "" for NaN; p-values below 1e-4 as "<0.0001".
std::string fmt(double v, int digits = 5);
std::string fmt_p(double p);

// The shortest text that reads back to the same double (std::to_chars), -0 as "0", "null" for
// NaN and infinities (the text that the JSON output carries for the same value).
std::string shortest_text(double v);

}  // namespace bpmcal::doe
