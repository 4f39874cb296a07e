#include <catch2/catch.hpp>

#include "reports/comparison_section.hpp"
#include "tests/reports/sample_views.hpp"
#include "tests/reports/xml_check.hpp"

using namespace bpmcal::reports;

namespace {

DatasetView with_strengths(const std::vector<double>& s) {
  DatasetView d;
  for (double v : s) d.specimens.push_back({"x", 25, 30, 1000, v, true, false, false});
  return d;
}

}  // namespace

TEST_CASE("two-sample KS distance against hand-worked samples") {
  // {1,2,3,4} vs {3,4,5,6}: after 2 the ECDFs are 1/2 and 0 -> D = 0.5.
  CHECK(two_sample_ks(with_strengths({1, 2, 3, 4}), with_strengths({3, 4, 5, 6})) == Approx(0.5));
  // Identical samples: 0. Disjoint samples: 1.
  CHECK(two_sample_ks(with_strengths({1, 2, 3}), with_strengths({3, 2, 1})) == Approx(0.0));
  CHECK(two_sample_ks(with_strengths({1, 2}), with_strengths({5, 6, 7})) == Approx(1.0));
  // Unequal sizes with ties: {1,2,2,3} vs {2,4}: at 2, 3/4 vs 1/2; at 3, 1 vs 1/2 -> 0.5.
  CHECK(two_sample_ks(with_strengths({1, 2, 2, 3}), with_strengths({2, 4})) == Approx(0.5));
  // Unbroken rocks do not count.
  DatasetView d = with_strengths({1, 2, 3, 4});
  d.specimens[0].broken = false;
  CHECK(two_sample_ks(d, with_strengths({2, 3, 4})) == Approx(0.0));
}

TEST_CASE("the comparison section renders both data sets in well-formed figures") {
  const DatasetView a = test::sample_dataset(60, 1), b = test::sample_dataset(50, 2);
  HtmlReport r("compare");
  add_comparison_section(r, a, b);
  const auto check = test::check_xml(r.html(), true);
  INFO(check.error.value_or(""));
  REQUIRE_FALSE(check.error);
  // Weibull, distribution functions, histograms, curves.
  CHECK(r.figure_count() == 4);
  const std::string h = comparison_histogram_figure(a, b).svg("h");
  REQUIRE_FALSE(test::check_xml(h, false).error);
  CHECK(h.find("measured (n = ") != std::string::npos);
  CHECK(h.find("simulated (n = ") != std::string::npos);
  CHECK(h.find("Density (1/MPa)") != std::string::npos);
}
