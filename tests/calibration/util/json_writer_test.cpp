#include <catch2/catch.hpp>
#include <cmath>

#include "calibration/util/json_writer.hpp"

using namespace bpmcal::calib;

TEST_CASE("JSON writer: nesting, escaping, non-finite numbers as null", "[labdata]") {
  JsonWriter j;
  j.begin_object();
  j.member("a", 1).member("s", "q\"u\\o\nte\t\x01");
  j.key("arr").begin_array().value(0.5).value(NAN).value(true).end_array();
  j.key("empty").begin_object().end_object();
  j.member("big", 1.0e300).member("neg_zero", -0.0);
  j.end_object();
  CHECK(j.str() ==
        "{\n  \"a\": 1,\n  \"s\": \"q\\\"u\\\\o\\nte\\t\\u0001\",\n  \"arr\": [\n    0.5,\n    null,\n    true\n  ],\n"
        "  \"empty\": {},\n  \"big\": 1e+300,\n  \"neg_zero\": 0\n}\n");
  JsonWriter open;
  open.begin_array();
  CHECK_THROWS(open.str());
  JsonWriter bad;
  bad.begin_object();
  CHECK_THROWS(bad.value(1));
}
