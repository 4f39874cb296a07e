#pragma once
// A small JSON reader (RFC 8259) for the files bpmcal writes itself — calibration.json of a
// calibration campaign — since no JSON library is installed. A document becomes a tree of
// JsonValue; each value remembers the line it starts on, so that a wrong or missing key is
// reported as "file:line: key: what was expected". Object members keep their file order.
// Strings are decoded (escapes, \uXXXX with surrogate pairs) to UTF-8. Numbers are read with
// std::from_chars (locale-independent).
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace bpmcal::reports {

struct JsonValue {
  enum class Type { null, boolean, number, string, array, object };
  Type type = Type::null;
  bool boolean = false;
  double number = 0.0;
  std::string text;                                         // string
  std::vector<JsonValue> items;                             // array
  std::vector<std::pair<std::string, JsonValue>> members;   // object, in file order
  long line = 0;                                            // 1-based line where the value starts

  bool is_null() const { return type == Type::null; }
  // The member `key` of an object, or nullptr (also when this is not an object).
  const JsonValue* find(std::string_view key) const;
};

const char* json_type_name(JsonValue::Type type);

// Parses a whole document; throws InputError("file:line: json: what") on a syntax error.
JsonValue parse_json(std::string_view text, const std::string& file);

}  // namespace bpmcal::reports
