#pragma once
// A delimited text table with the position of every cell, for "file:line:column" messages.
// Handles ',' (CSV, RFC 4180 quoting without embedded newlines) and tab-separated rig logs;
// '#' lines before the header and blank lines are skipped. Units live in the header names:
// "force_N", "displacement_mm" (column_unit splits them).
#include <string>
#include <vector>

namespace bpmcal::calib {

struct CsvOptions {
  char delimiter = ',';
  int skip_lines = 0;  // lines to drop before the header (rig preambles)
};

struct CsvRow {
  long line = 0;  // 1-based line in the file
  std::vector<std::string> cells;
};

struct CsvTable {
  std::string file;  // for messages
  long header_line = 0;
  std::vector<std::string> header;
  std::vector<CsvRow> rows;

  // Index of the column named exactly `name`, or -1.
  int column(const std::string& name) const;
};

// Throws InputError (file:line: ...) for a ragged row or an unterminated quote.
CsvTable parse_csv(const std::string& text, const std::string& file, const CsvOptions& options = {});
CsvTable read_csv_file(const std::string& path, const CsvOptions& options = {});

// Reads a whole file; InputError when it cannot be read.
std::string read_text_file(const std::string& path);

// Quotes a cell for CSV output when it holds a delimiter, a quote or leading/trailing blanks.
std::string csv_cell(const std::string& s);

// A header "<quantity>_<unit>" with a known unit: the SI factor of the unit, or 0 when `header`
// is not `quantity` followed by a known unit of that kind. kinds: "length", "force", "time",
// "mass".
double unit_factor(const std::string& header, const std::string& quantity, const std::string& kind);

// Column of quantity (any known unit) in the table: index and SI factor; index -1 if absent.
struct UnitColumn {
  int index = -1;
  double to_si = 0.0;
  std::string name;
};
UnitColumn find_unit_column(const CsvTable& t, const std::string& quantity, const std::string& kind);

}  // namespace bpmcal::calib
