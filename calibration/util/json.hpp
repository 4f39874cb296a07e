#pragma once
// JSON output through nlohmann-json: results are built as nlohmann::ordered_json values (keys
// stay in the order inserted, so files keep their layout) and serialised once by json_text.
//
// Numbers keep the values our files have always carried: json_number rounds a double to the
// 15 significant digits of format_number (number_text.hpp), so that a decimal read from an
// input file reads back as the same double; nlohmann prints that double with Grisu2, a text
// that always reads back to the same double and is the shortest one for nearly every value
// (a few get 16 or 17 digits: 0.0005932090012458219 for 0.000593209001245822). A whole number
// prints as "1.0". Non-finite numbers have no JSON form: null.
#include <filesystem>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

namespace bpmcal::calib {

// The double that format_number(v) denotes (-0 folded into 0). Non-finite values pass through.
double json_number(double v);

// json_number(v), or null when v is NaN or infinite.
nlohmann::ordered_json json_number_or_null(double v);

// A field of a result: floating-point numbers through json_number_or_null, everything else
// (integers, booleans, strings) as nlohmann writes it, vectors element by element. Writing every
// field through json_value keeps a double from reaching the file with 17 digits.
template <class T>
nlohmann::ordered_json json_value(const T& v) {
  if constexpr (std::is_floating_point_v<T>) {
    return json_number_or_null(static_cast<double>(v));
  } else {
    return v;
  }
}

template <class T>
nlohmann::ordered_json json_value(const std::vector<T>& v) {
  auto a = nlohmann::ordered_json::array();
  for (const auto& x : v) a.push_back(json_value(x));
  return a;
}

// Two-space indented text with a final newline. Invalid UTF-8 in a string (a file name from a
// foreign file system, a note from a rig) is replaced by U+FFFD instead of throwing.
std::string json_text(const nlohmann::ordered_json& j);

// json_text(j) written through io::write_file_atomic.
void json_write_file_atomic(const std::filesystem::path& path, const nlohmann::ordered_json& j);

}  // namespace bpmcal::calib
