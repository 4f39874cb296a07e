#pragma once
// Numbers as text, both ways, independent of the C locale (a Swedish locale must not turn '.'
// into ','): std::to_chars / std::from_chars only.
#include <optional>
#include <string>
#include <string_view>

namespace bpmcal::calib {

// Canonical text of a double: 15 significant digits, trailing zeros dropped, so that any
// decimal with at most 15 significant digits that was parsed into a double prints back as the
// same text (DBL_DIG = 15), which keeps our files byte-stable through read/write cycles.
// NaN gives "nan", infinities "inf"/"-inf".
std::string format_number(double v);

// Fixed number of decimals (tables for people: statistics, reports).
std::string format_fixed(double v, int decimals);

// printf's "%.<digits>g": a few significant digits for messages and terminal tables.
std::string format_significant(double v, int digits = 4);

// Parses a whole cell as a finite or non-finite double ("nan" is accepted: the checks report
// it with its place). decimal_comma: a single ',' is the decimal mark (Swedish rig software
// writes "12,5"). Leading/trailing blanks are ignored. nullopt when the cell is not a number.
std::optional<double> parse_number(std::string_view cell, bool decimal_comma = false);

std::string_view trim(std::string_view s);

}  // namespace bpmcal::calib
