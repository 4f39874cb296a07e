#include "doe/plackett_burman.hpp"

#include "doe/design_error.hpp"

namespace bpmcal::doe {
namespace {

bool is_prime(int q) {
  if (q < 2) return false;
  for (int d = 2; d * d <= q; ++d)
    if (q % d == 0) return false;
  return true;
}

// N x (N-1) design columns (+-1), each column summing to zero; empty when N is unsupported.
Eigen::MatrixXd pb_columns(int n) {
  if (n < 4 || n % 4 != 0) return {};
  const int q = n - 1;
  if (is_prime(q) && q % 4 == 3) {
    std::vector<int> chi(static_cast<std::size_t>(q), -1);
    chi[0] = 1;
    for (int x = 1; x < q; ++x) chi[static_cast<std::size_t>((x * x) % q)] = 1;
    Eigen::MatrixXd m(n, q);
    for (int i = 0; i < q; ++i)
      for (int j = 0; j < q; ++j) m(i, j) = chi[static_cast<std::size_t>(((j - i) % q + q) % q)];
    m.row(q).setConstant(-1.0);
    return m;
  }
  // Sylvester doubling of the Hadamard matrix H = [1 | D] of the half size.
  Eigen::MatrixXd half;
  if (n == 4) {
    half.resize(2, 1);
    half << 1, -1;
  } else {
    half = pb_columns(n / 2);
  }
  if (half.size() == 0) return {};
  const int h = n / 2;
  Eigen::MatrixXd H(h, h);
  H.col(0).setOnes();
  H.rightCols(h - 1) = half;
  Eigen::MatrixXd big(n, n);
  big << H, H, H, -H;
  return big.rightCols(n - 1);
}

}  // namespace

bool plackett_burman_supported(int runs) { return pb_columns(runs).size() > 0; }

Design plackett_burman(int k, int runs) {
  if (k < 1) throw DesignError("a Plackett-Burman design needs at least one factor");
  if (runs == 0) {
    runs = 4;
    while (runs < k + 1 || !plackett_burman_supported(runs)) runs += 4;
  }
  Eigen::MatrixXd m = pb_columns(runs);
  if (m.size() == 0)
    throw DesignError("no Plackett-Burman design with " + std::to_string(runs) +
                      " runs here (available: multiples of 4 with N-1 a prime = 3 mod 4, e.g. 8, 12, 20, 24, 44, 48, and twice those: 16, 24, 32, 40, ...)");
  if (k > runs - 1)
    throw DesignError(std::to_string(k) + " factors do not fit a " + std::to_string(runs) + "-run Plackett-Burman design (at most " +
                      std::to_string(runs - 1) + ")");
  Design d = make_design("pb", m.leftCols(k), PointType::factorial);
  return d;
}

}  // namespace bpmcal::doe
