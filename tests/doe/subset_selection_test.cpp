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
