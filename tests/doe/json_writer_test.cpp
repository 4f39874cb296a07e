// The JSON writer: exact output for a small document, escaping per RFC 8259, shortest
// round-trip numbers, non-finite numbers as null.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "doe/json_writer.hpp"

using bpmcal::doe::JsonWriter;

TEST_CASE("JSON writer output is exact and stable", "[json]") {
  JsonWriter w;
  w.begin_object();
  w.field("name", "a\"b\\c\n\x01");
  w.field("n", 3).field("x", 0.1).field("ok", true);
  w.key("v").begin_array(true).value(1.5).value(-2.0).value(std::numeric_limits<double>::quiet_NaN()).end_array();
  w.key("o").begin_object().end_object();
  w.key("list").begin_array().begin_object().field("t", "A").end_object().end_array();
  w.end_object();
  const std::string expected =
      "{\n"
      "  \"name\": \"a\\\"b\\\\c\\n\\u0001\",\n"
      "  \"n\": 3,\n"
      "  \"x\": 0.1,\n"
      "  \"ok\": true,\n"
      "  \"v\": [1.5, -2, null],\n"
      "  \"o\": {},\n"
      "  \"list\": [\n"
      "    {\n"
      "      \"t\": \"A\"\n"
      "    }\n"
      "  ]\n"
      "}\n";
  CHECK(w.str() == expected);
}

TEST_CASE("JSON numbers read back to the same double", "[json]") {
  for (double v : {1.0 / 3.0, 1e-300, 6.02214076e23, -0.0, 123456789.123456789, 5e-324}) {
    const std::string s = JsonWriter::number(v);
    CHECK(std::strtod(s.c_str(), nullptr) == v);
  }
  CHECK(JsonWriter::number(std::numeric_limits<double>::infinity()) == "null");
}
