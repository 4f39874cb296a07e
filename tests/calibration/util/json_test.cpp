#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "calibration/util/json.hpp"

using namespace bpmcal::calib;
using nlohmann::ordered_json;

namespace {
std::string dumped(double v) { return json_number_or_null(v).dump(); }
}  // namespace

TEST_CASE("json_number prints the 15 significant digits of format_number", "[util]") {
  CHECK(dumped(0.1 + 0.2) == "0.3");
  CHECK(dumped(1.0 / 3.0) == "0.333333333333333");
  CHECK(dumped(2.0 / 3.0) == "0.666666666666667");
  CHECK(dumped(13.29) == "13.29");
  CHECK(dumped(1e-7) == "1e-07");
  CHECK(dumped(1e300) == "1e+300");
  CHECK(dumped(-0.0) == "0.0");
}

TEST_CASE("json_number_or_null writes NaN and infinities as null", "[util]") {
  CHECK(json_number_or_null(std::nan("")).is_null());
  CHECK(json_number_or_null(std::numeric_limits<double>::infinity()).is_null());
  CHECK(json_number_or_null(-std::numeric_limits<double>::infinity()).is_null());
  CHECK(std::isnan(json_number(std::nan(""))));
}

TEST_CASE("json_text keeps insertion order, indents by two and ends with a newline", "[util]") {
  ordered_json j;
  j["z"] = 1;
  j["a"] = ordered_json::array({0.5, nullptr, true});
  j["e"] = ordered_json::object();
  CHECK(json_text(j) == "{\n  \"z\": 1,\n  \"a\": [\n    0.5,\n    null,\n    true\n  ],\n  \"e\": {}\n}\n");
}

TEST_CASE("json_text replaces invalid UTF-8 instead of throwing", "[util]") {
  ordered_json j;
  j["s"] = std::string("ok\xff");
  std::string text;
  REQUIRE_NOTHROW(text = json_text(j));
  CHECK(text == "{\n  \"s\": \"ok\xEF\xBF\xBD\"\n}\n");
}
