#include "calibration/util/toml_string.hpp"

#include <nlohmann/json.hpp>

namespace bpmcal::calib {

std::string toml_basic_string(const std::string& s) {
  const std::string q = nlohmann::json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(q.size());
  for (char c : q) {
    if (c == '\x7f') out += "\\u007f";
    else out += c;
  }
  return out;
}

}  // namespace bpmcal::calib
