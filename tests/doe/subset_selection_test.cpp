// Column-pivoted subset selection against hand-computed projections.
#include <catch2/catch.hpp>
#include <cmath>

#include "doe/subset_selection.hpp"

using namespace bpmcal::doe;

TEST_CASE("subset selection takes the largest column then the largest part the chosen ones leave",
          "[subset_selection]") {
  // Responses x parameters. Column 0 moves response 0 strongly; column 1 is column 0 scaled by
  // 0.5 plus a small part 0.03 along response 2 (a second strength parameter: nearly collinear);
  // column 2 moves response 1 (a stiffness); column 3 is tiny.
  Eigen::MatrixXd S(3, 4);
  S << 2.0, 1.0, 0.1, 0.01,
       0.0, 0.0, 0.4, 0.0,
       0.0, 0.03, 0.0, 0.02;
  const SubsetSelection r = select_columns(S, 0.1, 3);
  REQUIRE(r.chosen == std::vector<int>{0, 2});
  CHECK(r.unique[0] == Approx(2.0));
  CHECK(r.unique[2] == Approx(0.4));                   // orthogonal to column 0 but for 0.1
  CHECK(r.unique[1] == Approx(0.03).margin(1e-12));    // collinear with column 0: only 0.03 is its own
  CHECK(r.unique[3] == Approx(0.02).margin(1e-12));
  CHECK(r.norm[1] == Approx(std::sqrt(1.0 + 0.03 * 0.03)));
  // A lower threshold takes the collinear column too, and the cap stops the choice.
  CHECK(select_columns(S, 0.025, 4).chosen == std::vector<int>{0, 2, 1});
  CHECK(select_columns(S, 0.0, 2).chosen == std::vector<int>{0, 2});
  CHECK(select_columns(S, 5.0, 4).chosen.empty());
}

TEST_CASE("left-out compensation: how far the chosen parameters move to absorb a left-out one",
          "[subset_selection]") {
  // The matrix above, columns 0 and 2 chosen. Column 1 (a bond radius beside the bond strength,
  // column 0) moves response 0 by half of column 0's effect: with it held at its centre and its
  // truth at +1, column 0 must move by -0.5 to give the same response 0, and column 2 not at all;
  // the 0.03 along response 2 that neither chosen column has stays unexplained.
  Eigen::MatrixXd S(3, 4);
  S << 2.0, 1.0, 0.1, 0.01,
       0.0, 0.0, 0.4, 0.0,
       0.0, 0.03, 0.0, 0.02;
  const Eigen::MatrixXd C = left_out_compensation(S, {0, 2});
  REQUIRE(C.rows() == 2);
  REQUIRE(C.cols() == 4);
  CHECK(C(0, 1) == Approx(-0.5));
  CHECK(C(1, 1) == Approx(0.0).margin(1e-12));
  CHECK(C(0, 3) == Approx(-0.005));
  CHECK(C(1, 3) == Approx(0.0).margin(1e-12));
  // Chosen columns compensate nothing.
  CHECK(C(0, 0) == 0.0);
  CHECK(C(1, 2) == 0.0);

  // Over-determined: both chosen columns move two of three responses, the left-out one only the
  // first. Normal equations by hand: [[2,1],[1,2]] c = -(1, 0), so c = (-2/3, 1/3), leaving the
  // residual (1/3, -1/3, 1/3), orthogonal to both chosen columns.
  Eigen::MatrixXd T(3, 3);
  T << 1.0, 0.0, 1.0,
       1.0, 1.0, 0.0,
       0.0, 1.0, 0.0;
  const Eigen::MatrixXd D = left_out_compensation(T, {0, 1});
  CHECK(D(0, 2) == Approx(-2.0 / 3.0));
  CHECK(D(1, 2) == Approx(1.0 / 3.0));
  const Eigen::Vector3d residual = T.col(0) * D(0, 2) + T.col(1) * D(1, 2) + T.col(2);
  CHECK(T.col(0).dot(residual) == Approx(0.0).margin(1e-12));
  CHECK(T.col(1).dot(residual) == Approx(0.0).margin(1e-12));
  CHECK(left_out_compensation(T, {}).size() == 0);
}
