#include <catch2/catch.hpp>

#include "reports/dataset_section.hpp"
#include "reports/doe_section.hpp"
#include "reports/html_report.hpp"
#include "tests/reports/sample_views.hpp"
#include "tests/reports/xml_check.hpp"

using namespace bpmcal::reports;

namespace {

std::size_t count_of(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

HtmlReport sample_report() {
  HtmlReport r("bpmcal report — sample");
  r.subtitle("Synthetic inputs for the rendering test");
  add_dataset_sections(r, test::sample_dataset());
  add_doe_sections(r, test::sample_doe());
  r.provenance("dataset", "sample <in memory>");
  return r;
}

}  // namespace

TEST_CASE("an HTML report is well formed, self-contained and escapes its text") {
  HtmlReport r("Title <&>");
  r.section("One").paragraph("a < b & c").note("careful", "warning");
  Table t;
  t.caption = "units in headers";
  t.columns = {{"Critical force", "N"}, {"Record", "", false}};
  t.rows = {{"8000", "R1 <x>"}};
  t.row_classes = {"error"};
  r.table(t);
  const std::string h = r.html();
  const auto check = test::check_xml(h, true);
  INFO(check.error.value_or(""));
  REQUIRE_FALSE(check.error);
  CHECK(h.find("Title &lt;&amp;&gt;") != std::string::npos);
  CHECK(h.find("a &lt; b &amp; c") != std::string::npos);
  CHECK(h.find("Critical force <span class=\"unit\">(N)</span>") != std::string::npos);
  CHECK(h.find("<tr class=\"error\">") != std::string::npos);
  // No scripts, no external resources.
  CHECK(check.elements.count("script") == 0);
  CHECK(check.elements.count("link") == 0);
  CHECK(h.find("http://") == std::string::npos);
  CHECK(h.find("https://") == std::string::npos);
}

TEST_CASE("a full sample report has every figure inline, unique ids and identical bytes on rerun") {
  const HtmlReport r = sample_report();
  const std::string h = r.html();
  const auto check = test::check_xml(h, true);
  INFO(check.error.value_or(""));
  REQUIRE_FALSE(check.error);
  // Weibull, histogram, Fc-D, Fc-m, curves; Pareto, half-normal, main effects, 2 interactions, surface.
  CHECK(r.figure_count() == 11);
  CHECK(check.elements.at("svg") == 11);
  CHECK(count_of(h, "<figcaption>") == 11);
  // The only namespace URI is SVG's; nothing else points outside the file.
  CHECK(count_of(h, "http://") == count_of(h, "http://www.w3.org/2000/svg"));
  for (int k = 1; k <= 11; ++k) CHECK(count_of(h, "id=\"fig" + std::to_string(k) + "-title\"") == 1);
  CHECK(sample_report().html() == h);
}
