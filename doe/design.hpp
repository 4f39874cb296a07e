#pragma once
// A design: its runs in standard order, in coded units (-1..+1 for the factorial part), with
// the bookkeeping an experimenter needs (standard order, randomised run order, block, point
// type) and, for regular two-level fractions, the defining relation that fixes the aliasing.
#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "doe/two_level.hpp"

namespace bpmcal::doe {

enum class PointType { factorial, center, axial, edge, lhs };
const char* point_type_name(PointType t);
std::optional<PointType> parse_point_type(const std::string& s);

struct Design {
  std::string kind;             // "full", "general", "fractional", "pb", "ccd", "bbd", "lhs"
  int k = 0;                    // number of factors
  Eigen::MatrixXd coded;        // runs x k, rows in standard order
  std::vector<int> std_order;   // 1-based standard order of each row
  std::vector<int> run_order;   // 1-based (randomised) run order of each row
  std::vector<int> block;       // 1-based block of each row
  std::vector<PointType> point_type;
  std::optional<DefiningRelation> relation;  // regular two-level fractions and full 2^k
  std::vector<std::uint32_t> block_effects;  // words confounded with blocks (two-level blocking)
  std::vector<std::string> notes;            // human-readable facts, echoed into outputs

  int runs() const { return static_cast<int>(coded.rows()); }
};

// Wraps a coded matrix as a design in standard order, one block, run order = standard order.
Design make_design(std::string kind, Eigen::MatrixXd coded, PointType type);

// Appends `rows` (same point type for all) to the design, in block `block`.
void append_runs(Design& d, const Eigen::MatrixXd& rows, PointType type, int block);

// n centre points (all factors at coded 0) in every block.
void add_center_points(Design& d, int n_per_block);

// The whole design repeated `r` times (r >= 1); replicate i keeps the blocks of the original.
void replicate(Design& d, int r);

// Standard order is kept; run_order becomes a seeded random permutation within each block,
// blocks run one after the other (a block is a restriction on randomisation).
void randomize_run_order(Design& d, std::uint64_t seed);

// Number of distinct blocks.
int block_count(const Design& d);

}  // namespace bpmcal::doe
