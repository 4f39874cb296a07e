#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "calibration/util/input_error.hpp"
#include "reports/json_value.hpp"

using bpmcal::InputError;
using bpmcal::reports::JsonValue;
using bpmcal::reports::parse_json;

TEST_CASE("json reader: values and types and member order and lines") {
  const std::string text =
      "{\n"
      "  \"b\": [1, -2.5e3, 0.125, 1E-2],\n"
      "  \"a\": {\"t\": true, \"f\": false, \"n\": null},\n"
      "  \"s\": \"x\\\"y\\\\z\\/\\n\\u00e9\\ud83d\\ude00\"\n"
      "}\n";
  const JsonValue v = parse_json(text, "t.json");
  REQUIRE(v.type == JsonValue::Type::object);
  REQUIRE(v.members.size() == 3);
  CHECK(v.members[0].first == "b");  // file order, not sorted
  CHECK(v.members[1].first == "a");
  const JsonValue& b = *v.find("b");
  REQUIRE(b.items.size() == 4);
  CHECK(b.items[0].number == 1.0);
  CHECK(b.items[1].number == -2500.0);
  CHECK(b.items[2].number == 0.125);
  CHECK(b.items[3].number == 0.01);
  CHECK(b.line == 2);
  const JsonValue& a = *v.find("a");
  CHECK(a.line == 3);
  CHECK(a.find("t")->boolean);
  CHECK(a.find("f")->type == JsonValue::Type::boolean);
  CHECK_FALSE(a.find("f")->boolean);
  CHECK(a.find("n")->is_null());
  CHECK(a.find("missing") == nullptr);
  // é is C3 A9 in UTF-8; U+1F600 (surrogates D83D DE00) is F0 9F 98 80.
  CHECK(v.find("s")->text == "x\"y\\z/\n\xC3\xA9\xF0\x9F\x98\x80");
  CHECK(v.find("s")->line == 4);
  CHECK(parse_json("  []  ", "t").items.empty());
  CHECK(parse_json("-0", "t").number == 0.0);
}

TEST_CASE("json reader: syntax errors name the file and line") {
  auto message = [](const std::string& text) {
    try {
      parse_json(text, "bad.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(message("{\n\"a\": 1,\n}") .find("bad.json:3: json: expected a quoted member name") == 0);
  CHECK(message("[1, 2") .find("bad.json:1: json: expected ',' or ']'") == 0);
  CHECK(message("{\"a\" 1}").find("expected ':'") != std::string::npos);
  CHECK(message("\"abc").find("unterminated string") != std::string::npos);
  CHECK(message("01").find("unexpected text after the end") != std::string::npos);  // no leading zeros
  CHECK(message("1.").find("malformed number") != std::string::npos);
  CHECK(message("[1e]").find("malformed number") != std::string::npos);
  CHECK(message("\"\\q\"").find("unknown escape") != std::string::npos);
  CHECK(message("\"\\ud83d\"").find("unpaired surrogate") != std::string::npos);
  CHECK(message("nul").find("unexpected character") != std::string::npos);
  CHECK(message("\n\n\n").find("bad.json:4: json: unexpected end") == 0);
  CHECK(message("[\"a\nb\"]").find("control character") != std::string::npos);
}
