#include <catch2/catch.hpp>
#include <cmath>

#include "reports/nice_ticks.hpp"

using namespace bpmcal::reports;
using Catch::Matchers::Equals;

// Expected values below are worked by hand from Heckbert's rule (step = 1, 2 or 5 x 10^k nearest
// to range / target, axis widened to whole steps).

static std::vector<double> rounded(const std::vector<double>& v) {
  std::vector<double> r;
  for (double x : v) r.push_back(std::round(x * 1e9) / 1e9);
  return r;
}

TEST_CASE("nice_step rounds to 1, 2, 5 times a power of ten") {
  CHECK(nice_step(0.2) == Approx(0.2));
  CHECK(nice_step(1.4) == Approx(1.0));
  CHECK(nice_step(1.6) == Approx(2.0));
  CHECK(nice_step(3.16) == Approx(5.0));
  CHECK(nice_step(7.5) == Approx(10.0));
  CHECK(nice_step(0.0185) == Approx(0.02));
  CHECK(nice_step(2400.0) == Approx(2000.0));
}

TEST_CASE("linear ticks on hand-worked ranges") {
  // 0..1, 5 intervals: raw step 0.2 -> 0.2.
  auto t = linear_ticks(0.0, 1.0, 5);
  CHECK_THAT(rounded(t.values), Equals(std::vector<double>{0, 0.2, 0.4, 0.6, 0.8, 1.0}));
  CHECK_THAT(t.labels, Equals(std::vector<std::string>{"0", "0.2", "0.4", "0.6", "0.8", "1"}));
  // -3.7..12.1, 5 intervals: raw 3.16 -> 5; widened to -5..15.
  t = linear_ticks(-3.7, 12.1, 5);
  CHECK_THAT(rounded(t.values), Equals(std::vector<double>{-5, 0, 5, 10, 15}));
  CHECK(t.lo == -5.0);
  CHECK(t.hi == 15.0);
  // 0.013..0.087, 4 intervals: raw 0.0185 -> 0.02; widened to 0..0.1.
  t = linear_ticks(0.013, 0.087, 4);
  CHECK_THAT(t.labels, Equals(std::vector<std::string>{"0", "0.02", "0.04", "0.06", "0.08", "0.1"}));
  // Exactly on the grid: 0.3 / 0.1 must not add a tick beyond 0.3.
  t = linear_ticks(0.1, 0.3, 2);
  CHECK_THAT(t.labels, Equals(std::vector<std::string>{"0.1", "0.2", "0.3"}));
  // Critical forces of SPB tests, 1.2..16.8 kN in N.
  t = linear_ticks(1200.0, 16800.0, 6);
  CHECK_THAT(t.labels, Equals(std::vector<std::string>{"0", "2000", "4000", "6000", "8000", "10000",
                                                       "12000", "14000", "16000", "18000"}));
  // A constant is widened, not divided by zero.
  t = linear_ticks(5.0, 5.0, 4);
  CHECK(t.lo < 5.0);
  CHECK(t.hi > 5.0);
}

TEST_CASE("large and small linear ticks switch to scientific labels") {
  auto t = linear_ticks(0.0, 4e9, 4);
  CHECK_THAT(t.labels, Equals(std::vector<std::string>{"0", "1e+09", "2e+09", "3e+09", "4e+09"}));
  t = linear_ticks(0.0, 4e-5, 4);
  CHECK(t.labels[1] == "1e-05");
}

TEST_CASE("log10 ticks: decades, 1-2-5 and the linear fallback") {
  // 3..4000 spans 1..10^4: decades, with minor ticks 2..9.
  auto t = log10_ticks(3.0, 4000.0, 6);
  CHECK_THAT(rounded(t.values), Equals(std::vector<double>{1, 10, 100, 1000, 10000}));
  CHECK_THAT(t.labels, Equals(std::vector<std::string>{"1", "10", "100", "1000", "10000"}));
  CHECK(t.minor.size() == 4 * 8);
  // 10^-2..10^10 with 4 ticks wanted: every third decade.
  t = log10_ticks(0.01, 1e10, 4);
  CHECK_THAT(t.labels, Equals(std::vector<std::string>{"0.001", "1", "1000", "1e+06", "1e+09", "1e+12"}));
  // 12..48: the 1-2-5 sequence 10, 20, 50.
  t = log10_ticks(12.0, 48.0, 5);
  CHECK_THAT(rounded(t.values), Equals(std::vector<double>{10, 20, 50}));
  CHECK(t.lo == Approx(10.0));
  CHECK(t.hi == Approx(50.0));
  // 15..45 mm rock heights: 10, 20, 50 as well.
  t = log10_ticks(15.0, 45.0, 5);
  CHECK_THAT(t.labels, Equals(std::vector<std::string>{"10", "20", "50"}));
  // 2..35 MPa strengths: 1.24 decades, too few for decade ticks alone: 2, 5, 10, 20, 50.
  t = log10_ticks(2.0, 35.0, 5);
  CHECK_THAT(t.labels, Equals(std::vector<std::string>{"2", "5", "10", "20", "50"}));
  // 12..18: fewer than 3 ticks of 1-2-5 (10, 20), so linear nice ticks 12, 14, 16, 18.
  t = log10_ticks(12.0, 18.0, 4);
  CHECK_THAT(t.labels, Equals(std::vector<std::string>{"12", "14", "16", "18"}));
}

TEST_CASE("Weibull-probability ticks: conventional probabilities, never crowded") {
  // Wide separation allowed: all of 1 %..99 % priority-one ticks within 0.02..0.98's cover.
  auto t = weibull_ticks(0.02, 0.98, 0.0);
  CHECK(t.lo == Approx(0.02));
  CHECK(t.hi == Approx(0.98));
  CHECK(t.labels.front() == "2");
  CHECK(t.labels.back() == "98");
  // With a minimum gap of 0.5 in ln(-ln(1-F)): 90 % (0.834) and 95 % (1.097) cannot both stay.
  t = weibull_ticks(0.005, 0.995, 0.5);
  for (std::size_t k = 1; k < t.values.size(); ++k) {
    const double gap = std::log(-std::log1p(-t.values[k])) - std::log(-std::log1p(-t.values[k - 1]));
    CHECK(gap >= 0.5 - 1e-12);
  }
  // The priority-one ticks survive: 1 %, 10 %, 50 %, 90 %.
  for (const char* must : {"1", "10", "50", "90"}) {
    CHECK(std::find(t.labels.begin(), t.labels.end(), std::string(must)) != t.labels.end());
  }
  // Ends snap outwards to tick values: 0.013..0.96 -> 1 %..98 %.
  t = weibull_ticks(0.013, 0.96, 0.3);
  CHECK(t.lo == Approx(0.01));
  CHECK(t.hi == Approx(0.98));
}
