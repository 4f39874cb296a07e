// Plackett-Burman, central composite, Box-Behnken and Latin hypercube designs against their
// defining properties; coding and run-order bookkeeping.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <set>

#include "doe/box_behnken.hpp"
#include "doe/central_composite.hpp"
#include "doe/design_error.hpp"
#include "doe/factor.hpp"
#include "doe/fractional_factorial.hpp"
#include "doe/latin_hypercube.hpp"
#include "doe/plackett_burman.hpp"

using namespace bpmcal::doe;

namespace {

std::string row_signs(const Eigen::MatrixXd& m, int row) {
  std::string s;
  for (int j = 0; j < m.cols(); ++j) s += m(row, j) > 0 ? '+' : '-';
  return s;
}

// Rotatability moment conditions (Box & Hunter 1957): odd moments vanish and
// sum x_i^4 = 3 sum x_i^2 x_j^2.
double rotatability_defect(const Eigen::MatrixXd& x) {
  const double s4 = x.col(0).array().pow(4).sum();
  const double s22 = (x.col(0).array().square() * x.col(1).array().square()).sum();
  return s4 / (3 * s22) - 1.0;
}

}  // namespace

TEST_CASE("Plackett-Burman designs have the published first rows and orthogonal columns", "[pb]") {
  // First rows from Plackett & Burman (1946), Biometrika 33, p. 323, typed by hand.
  struct Case { int n; const char* row; };
  const Case cases[] = {{8, "+++-+--"},
                        {12, "++-+++---+-"},
                        {20, "++--++++-+-+----++-"},
                        {24, "+++++-+-++--++--+-+----"}};
  for (const auto& c : cases) {
    CAPTURE(c.n);
    const Design d = plackett_burman(c.n - 1, c.n);
    CHECK(row_signs(d.coded, 0) == c.row);
    CHECK(row_signs(d.coded, c.n - 1) == std::string(static_cast<std::size_t>(c.n - 1), '-'));
    const Eigen::MatrixXd x = d.coded;
    CHECK((x.transpose() * x - c.n * Eigen::MatrixXd::Identity(c.n - 1, c.n - 1)).cwiseAbs().maxCoeff() == 0.0);
    CHECK(x.colwise().sum().cwiseAbs().maxCoeff() == 0.0);
  }
  for (int n : {16, 32, 40, 44, 48}) {
    CAPTURE(n);
    const Eigen::MatrixXd x = plackett_burman(n - 1, n).coded;
    CHECK((x.transpose() * x - n * Eigen::MatrixXd::Identity(n - 1, n - 1)).cwiseAbs().maxCoeff() == 0.0);
  }
  CHECK_THROWS_AS(plackett_burman(5, 28), DesignError);
  CHECK(plackett_burman(11).runs() == 12);
  CHECK(plackett_burman(12).runs() == 16);
}

TEST_CASE("PB12 two-factor interactions are partially aliased with +-1/3", "[pb]") {
  // Box, Hunter & Hunter (2005), section 7.2: in the 12-run design each 2FI column has
  // correlation +-1/3 with every main-effect column not in the interaction.
  const Eigen::MatrixXd x = plackett_burman(11, 12).coded;
  for (int a = 0; a < 11; ++a)
    for (int b = a + 1; b < 11; ++b) {
      const Eigen::VectorXd ab = x.col(a).cwiseProduct(x.col(b));
      for (int c = 0; c < 11; ++c) {
        if (c == a || c == b) continue;
        CHECK(std::fabs(ab.dot(x.col(c)) / 12.0) == Approx(1.0 / 3.0).epsilon(1e-12));
      }
    }
}

TEST_CASE("central composite designs: rotatable and orthogonal alpha", "[ccd]") {
  for (int k = 2; k <= 4; ++k) {
    CAPTURE(k);
    CcdOptions o;
    o.center = 5;
    const Design d = central_composite(k, o);
    const double F = std::pow(2.0, k);
    CHECK(d.runs() == static_cast<int>(F) + 2 * k + 5);
    CHECK(d.coded.maxCoeff() == Approx(std::pow(F, 0.25)).epsilon(1e-14));  // alpha = (2^k)^(1/4)
    CHECK(rotatability_defect(d.coded) == Approx(0.0).margin(1e-12));
  }
  CHECK(ccd_alpha(4, 2, 0, CcdAlpha::rotatable) == Approx(1.41421356).epsilon(1e-8));
  CHECK(ccd_alpha(8, 3, 0, CcdAlpha::rotatable) == Approx(1.68179283).epsilon(1e-8));
  // k = 5 uses the 16-run resolution V half fraction: alpha = 16^(1/4) = 2.
  CcdOptions o5;
  o5.center = 6;
  const Design d5 = central_composite(5, o5);
  CHECK(d5.runs() == 16 + 10 + 6);
  CHECK(d5.coded.maxCoeff() == Approx(2.0).epsilon(1e-14));

  // Orthogonal alpha: centred squared columns are mutually orthogonal.
  for (int k = 2; k <= 4; ++k) {
    CcdOptions oo;
    oo.alpha = CcdAlpha::orthogonal;
    oo.center = 3;
    const Design d = central_composite(k, oo);
    Eigen::MatrixXd sq = d.coded.array().square();
    sq.rowwise() -= sq.colwise().mean();
    const Eigen::MatrixXd g = sq.transpose() * sq;
    CHECK(std::fabs(g(0, 1)) < 1e-10 * g(0, 0));
  }
  CcdOptions face;
  face.variant = CcdVariant::face_centred;
  CHECK(central_composite(3, face).coded.cwiseAbs().maxCoeff() == 1.0);
  CcdOptions ins;
  ins.variant = CcdVariant::inscribed;
  const Design di = central_composite(2, ins);
  CHECK(di.coded.cwiseAbs().maxCoeff() == Approx(1.0));
  CHECK(di.coded(0, 0) == Approx(-1.0 / std::sqrt(2.0)));
}

TEST_CASE("Box-Behnken designs: size, levels, no corners, rotatability for k = 4 and 7", "[bbd]") {
  const int sizes[] = {0, 0, 0, 12, 24, 40, 48, 56};  // Box & Behnken (1960), without centre points
  for (int k = 3; k <= 7; ++k) {
    CAPTURE(k);
    const Design d = box_behnken(k, 3);
    CHECK(d.runs() == sizes[k] + 3);
    for (int i = 0; i < d.runs(); ++i) CHECK(d.coded.row(i).cwiseAbs().sum() < k);  // never a corner
    for (int j = 0; j < k; ++j) {
      std::set<double> lv(d.coded.col(j).data(), d.coded.col(j).data() + d.runs());
      CHECK(lv == std::set<double>{-1, 0, 1});
      CHECK(d.coded.col(j).sum() == 0.0);
    }
  }
  CHECK(rotatability_defect(box_behnken(4, 1).coded) == Approx(0.0).margin(1e-12));
  CHECK(rotatability_defect(box_behnken(7, 1).coded) == Approx(0.0).margin(1e-12));
  CHECK(std::fabs(rotatability_defect(box_behnken(3, 1).coded)) > 0.1);
  CHECK_THROWS_AS(box_behnken(8, 1), DesignError);
}

TEST_CASE("Latin hypercube: one run per stratum, seeded, maximin improves spread", "[lhs]") {
  LhsOptions o;
  o.runs = 20;
  o.seed = 7;
  const Design d = latin_hypercube(4, o);
  for (int j = 0; j < 4; ++j) {
    std::set<int> strata;
    for (int i = 0; i < 20; ++i) {
      const double u = (d.coded(i, j) + 1.0) / 2.0 * 20;
      CHECK(u >= 0.0);
      CHECK(u < 20.0);
      strata.insert(static_cast<int>(std::floor(u)));
    }
    CHECK(strata.size() == 20);
  }
  CHECK(latin_hypercube(4, o).coded == d.coded);  // bit-identical with the same seed
  LhsOptions other = o;
  other.seed = 8;
  CHECK(latin_hypercube(4, other).coded != d.coded);
  // The optimised design spreads runs at least as well as the unoptimised start, over seeds.
  int better = 0;
  for (std::uint64_t s = 1; s <= 5; ++s) {
    LhsOptions a = o, b = o;
    a.seed = b.seed = s;
    b.iterations = 0;
    const double dm = min_pairwise_distance(latin_hypercube(4, a).coded);
    const double d0 = min_pairwise_distance(latin_hypercube(4, b).coded);
    CHECK(dm >= d0 * 0.999);
    better += dm > d0 * 1.05;
  }
  CHECK(better >= 3);
}

TEST_CASE("coding between natural and coded units, linear and log", "[coding]") {
  Factor lin{"t", 10.0, 30.0, "s", Scale::linear, 2};
  CHECK(to_coded(lin, 10.0) == Approx(-1.0));
  CHECK(to_coded(lin, 25.0) == Approx(0.5));
  CHECK(to_natural(lin, 0.0) == Approx(20.0));
  Factor lg{"kn", 1e9, 1e11, "Pa", Scale::log, 2};
  CHECK(to_natural(lg, 0.0) == Approx(1e10).epsilon(1e-12));  // geometric mean
  CHECK(to_natural(lg, 0.5) == Approx(std::pow(10.0, 10.5)).epsilon(1e-12));
  CHECK(to_coded(lg, 1e11) == Approx(1.0).epsilon(1e-12));
  for (double x : {-1.7, -1.0, 0.3, 1.0}) CHECK(to_coded(lg, to_natural(lg, x)) == Approx(x).margin(1e-12));
  // The slope of the coding against a central difference of to_natural.
  for (const Factor* f : {&lin, &lg})
    for (double x : {-0.6, 0.0, 0.8}) {
      const double h = 1e-5, v = to_natural(*f, x);
      CHECK(natural_per_coded(*f, v) == Approx((to_natural(*f, x + h) - to_natural(*f, x - h)) / (2 * h)).epsilon(1e-8));
    }
  Factor bad{"x", 0.0, 1.0, "", Scale::log, 2};
  CHECK_THROWS(validate(bad));
}

TEST_CASE("centre points, replicates and seeded randomisation keep the standard order", "[design]") {
  Design d = full_factorial(3);
  block_count(d);
  replicate(d, 2);
  add_center_points(d, 3);
  REQUIRE(d.runs() == 19);
  randomize_run_order(d, 7);
  std::vector<int> ro = d.run_order;
  std::sort(ro.begin(), ro.end());
  for (int i = 0; i < 19; ++i) {
    CHECK(ro[static_cast<std::size_t>(i)] == i + 1);
    CHECK(d.std_order[static_cast<std::size_t>(i)] == i + 1);
  }
  Design e = full_factorial(3);
  replicate(e, 2);
  add_center_points(e, 3);
  randomize_run_order(e, 7);
  CHECK(e.run_order == d.run_order);
  randomize_run_order(e, 8);
  CHECK(e.run_order != d.run_order);
  CHECK(std::count(d.point_type.begin(), d.point_type.end(), PointType::center) == 3);
}
