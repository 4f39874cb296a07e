#pragma once
// Which columns of a sensitivity matrix a fit can determine: greedy column pivoting (Golub & Van
// Loan 2013, section 5.4.2, QR with column pivoting; its use for choosing identifiable parameter
// subsets: Brun, Reichert & Kuensch 2001, Water Resources Research 37, 1015-1030).
//
// S is responses x parameters (here: a parameter's main effect on each weighted residual over
// its screening range). Step by step the column with the largest part not explained by the
// columns already chosen (the norm of its component orthogonal to them) is chosen, while that
// norm is at least `min_norm` and fewer than `max_columns` are chosen. A parameter whose effect is
// large but the same as a chosen one's (strength from bond strength or from bond radius) is then
// left out: the data could not tell the two apart, and fitting both gives a ridge, not a value.
#include <Eigen/Dense>
#include <vector>

namespace bpmcal::doe {

struct SubsetSelection {
  std::vector<int> chosen;        // column indices in the order chosen
  std::vector<double> unique;     // per column: the norm of its unexplained part when chosen, or,
                                  // for a column not chosen, after the last choice
  std::vector<double> norm;       // per column: its full norm
};

SubsetSelection select_columns(const Eigen::MatrixXd& S, double min_norm, int max_columns);

// What leaving a column out costs the chosen ones. With the left-out parameter j held at its
// centre, a fit of the chosen parameters A absorbs whatever j's true value does to the responses:
// were j at coded u instead of 0, the chosen ones would move by C.col(j) * u to keep the responses
// (least squares, S_A C_j = -S_j in the least-squares sense: C_j = -pinv(S_A) S_j; the linear
// model of the screening, so a first-order estimate). C is chosen.size() x S.cols(), rows in the
// order of `chosen`; the columns of chosen parameters are zero. A chosen set with dependent
// columns gets the minimum-norm solution.
Eigen::MatrixXd left_out_compensation(const Eigen::MatrixXd& S, const std::vector<int>& chosen);

}  // namespace bpmcal::doe
