#include <catch2/catch.hpp>

#include "reports/number_format.hpp"
#include "reports/svg_writer.hpp"
#include "reports/xml_text.hpp"
#include "tests/reports/xml_check.hpp"

using namespace bpmcal::reports;

TEST_CASE("xml_escape replaces the five special characters and control bytes") {
  CHECK(xml_escape("a<b & c>\"d\" 'e'") == "a&lt;b &amp; c&gt;&quot;d&quot; &#39;e&#39;");
  CHECK(xml_escape("plain µm²") == "plain µm²");  // UTF-8 passes through
  CHECK(xml_escape(std::string("bell\x07")) == "bell\xEF\xBF\xBD");
  CHECK(xml_escape("tab\tnl\n") == "tab\tnl\n");
}

TEST_CASE("the XML checker itself rejects what it must") {
  CHECK_FALSE(test::check_xml("<a><b></b></a>").error);
  CHECK(test::check_xml("<a><b></a></b>").error);
  CHECK(test::check_xml("<a>x & y</a>").error);
  CHECK(test::check_xml("<a>x &lt; y</a>").error == std::nullopt);
  CHECK(test::check_xml("<a x=\"1 < 2\"/>").error);
  CHECK(test::check_xml("<a><b>").error);
  CHECK(test::check_xml("<a x=1/>").error);
  CHECK(test::check_xml("<a/><b/>").error);
}

TEST_CASE("SvgWriter escapes hostile text and attributes and stays well formed") {
  SvgWriter w(100, 50);
  w.open("g", {{"class", "a\"b<c>&"}});
  w.text("text", {{"x", "1"}}, "</svg><script>alert('x')</script> & more");
  w.leaf("rect", {{"width", format_px(10)}});
  const std::string svg = w.finish();
  const auto check = test::check_xml(svg);
  INFO(svg);
  REQUIRE_FALSE(check.error);
  CHECK(check.elements.count("script") == 0);
  CHECK(check.elements.at("svg") == 1);
  CHECK(svg.find("&lt;/svg&gt;&lt;script&gt;") != std::string::npos);
}

TEST_CASE("number formatting is fixed, trimmed and locale independent") {
  CHECK(format_fixed(3.14159, 2) == "3.14");
  CHECK(format_fixed(2.50, 2) == "2.5");
  CHECK(format_fixed(2.0, 3) == "2");
  CHECK(format_fixed(-0.0001, 2) == "0");  // no "-0"
  CHECK(format_fixed(1234567.0, 0) == "1234567");
  CHECK(format_px(12.345678) == "12.35");
  CHECK(format_significant(13.2912, 4) == "13.29");
  CHECK(format_significant(0.000123456, 3) == "0.000123");
  CHECK(format_significant(1.5e9, 3) == "1.5e+09");
  CHECK(format_significant(-2.0e-6, 2) == "-2e-06");
  CHECK(format_significant(0.0, 3) == "0");
  CHECK(format_significant(std::nan(""), 3) == "\xE2\x80\x93");
  std::setlocale(LC_ALL, "sv_SE.UTF-8");  // a decimal-comma locale, if installed
  CHECK(format_fixed(12.5, 1) == "12.5");
  std::setlocale(LC_ALL, "C");
}
