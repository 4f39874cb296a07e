#pragma once
// The design file: CSV with units in the headers, '#' comment lines echoing how it was made.
//
//   # bpmcal doe design
//   # kind: fractional
//   # command: type=fractional resolution=4 runs=0 generators="" center=4 seed=7 ...
//   # factor: A name=kn low=1000000000 high=100000000000 units=Pa scale=log
//   # defining_relation: I = ABCE = ADEF = BCDF
//   std_order,run_order,block,point_type,kn_coded,...,kn_Pa,...[,response columns]
//
// Rows are written in run order. Columns: std_order and run_order (1-based), block (1-based),
// point_type (factorial|center|axial|edge|lhs), one <name>_coded column per factor, then one
// natural column per factor named <name>_<units> (or <name> without units), then any response
// columns the experimenter appends (e.g. strength_MPa). The coded columns are what the
// analysis uses; the natural ones are for running the experiment.
#include <string>
#include <vector>

#include "doe/design.hpp"
#include "doe/factor.hpp"

namespace bpmcal::calib {

std::string natural_column_name(const doe::Factor& f);

std::string write_design_csv(const doe::Design& d, const std::vector<doe::Factor>& factors,
                             const std::vector<std::string>& comment_lines);

struct DesignFile {
  doe::Design design;
  std::vector<doe::Factor> factors;
  std::vector<std::string> response_names;  // columns after the natural ones
  std::vector<std::vector<std::string>> response_cells;  // [column][row], raw text
  std::vector<long> row_lines;              // file line of each row
  long header_line = 0;
  std::string path;
};

// Throws InputError "FILE:LINE: column N (header): what" for a malformed file.
DesignFile read_design_csv(const std::string& path);

// The response column `name` as numbers; InputError naming file, line and column for a missing
// column, an empty or non-numeric cell.
Eigen::VectorXd response_values(const DesignFile& f, const std::string& name);

}  // namespace bpmcal::calib
