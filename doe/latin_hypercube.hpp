#pragma once
// Maximin Latin hypercube (McKay, Beckman & Conover 1979; Morris & Mitchell 1995).
//
// n runs in [-1, 1]^k: each factor's range is cut into n equal strata and every stratum holds
// exactly one run (a random point inside it, seeded). The strata are then permuted to spread
// the runs: random swaps of two runs' strata within one column are kept when they lower the
// Morris-Mitchell criterion phi_p = (sum_{i<j} d_ij^-p)^(1/p) (p = 15), which for large p
// ranks designs as the maximin distance does but is smooth enough to climb. Swaps keep the
// Latin property, so stratification holds at every step. Same (n, k, seed) -> same design.
#include <cstdint>

#include "doe/design.hpp"

namespace bpmcal::doe {

struct LhsOptions {
  int runs = 10;
  std::uint64_t seed = 1;
  int iterations = -1;  // swap attempts; -1: 200 * n * k (capped at 200000); 0: random LHS
};

Design latin_hypercube(int k, const LhsOptions& o);

// Smallest Euclidean distance between two runs (coded units).
double min_pairwise_distance(const Eigen::MatrixXd& x);

}  // namespace bpmcal::doe
