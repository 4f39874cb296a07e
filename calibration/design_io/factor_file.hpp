#pragma once
// The factor file (TOML) of `bpmcal doe design`: one [[factor]] table per factor, in order.
//   [[factor]]
//   name   = "kn"          # identifier: letters, digits, '_' (column headers use it)
//   low    = 1.0e9         # natural value at coded -1
//   high   = 1.0e11        # natural value at coded +1
//   units  = "Pa"          # optional, no spaces or commas; goes into the CSV header
//   scale  = "log"         # optional: "linear" (default) or "log" (needs low > 0)
//   levels = 3             # optional: levels in a general full factorial (default 2)
// Errors are bpmcal::InputError "FILE:LINE: factor[i].key: what was expected".
#include <string>
#include <vector>

#include "doe/factor.hpp"

namespace bpmcal::calib {

std::vector<doe::Factor> read_factor_file(const std::string& path);
std::vector<doe::Factor> parse_factor_toml(const std::string& text, const std::string& source_name);

}  // namespace bpmcal::calib
