#include "calibration/util/json.hpp"

#include <cmath>

#include "calibration/util/atomic_file.hpp"
#include "calibration/util/number_text.hpp"

namespace bpmcal::calib {

double json_number(double v) {
  if (!std::isfinite(v)) return v;
  if (v == 0.0) return 0.0;
  // format_number's text always parses: it is to_chars output of a finite double.
  return parse_number(format_number(v)).value();
}

nlohmann::ordered_json json_number_or_null(double v) {
  if (!std::isfinite(v)) return nullptr;
  return json_number(v);
}

std::string json_text(const nlohmann::ordered_json& j) {
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

void json_write_file_atomic(const std::filesystem::path& path, const nlohmann::ordered_json& j) {
  io::write_file_atomic(path, json_text(j));
}

}  // namespace bpmcal::calib
