#include "doe/factor.hpp"

#include <cmath>
#include <stdexcept>

namespace bpmcal::doe {

double to_coded(const Factor& f, double v) {
  if (f.scale == Scale::log)
    return (2.0 * std::log(v) - (std::log(f.high) + std::log(f.low))) / (std::log(f.high) - std::log(f.low));
  return (2.0 * v - (f.high + f.low)) / (f.high - f.low);
}

double to_natural(const Factor& f, double x) {
  // The ends are returned exactly, so a design file shows the values the user typed.
  if (x == -1.0) return f.low;
  if (x == 1.0) return f.high;
  if (f.scale == Scale::log) {
    if (x == 0.0) return std::sqrt(f.low * f.high);
    const double lo = std::log(f.low), hi = std::log(f.high);
    return std::exp(0.5 * (hi + lo) + 0.5 * x * (hi - lo));
  }
  return 0.5 * (f.high + f.low) + 0.5 * x * (f.high - f.low);
}

double natural_per_coded(const Factor& f, double natural) {
  return f.scale == Scale::log ? natural * 0.5 * (std::log(f.high) - std::log(f.low)) : 0.5 * (f.high - f.low);
}

void validate(const Factor& f) {
  if (f.name.empty()) throw std::invalid_argument("factor name must not be empty");
  if (!std::isfinite(f.low) || !std::isfinite(f.high))
    throw std::invalid_argument("factor '" + f.name + "': low and high must be finite");
  if (!(f.low < f.high)) throw std::invalid_argument("factor '" + f.name + "': low must be < high");
  if (f.scale == Scale::log && !(f.low > 0.0))
    throw std::invalid_argument("factor '" + f.name + "': scale = \"log\" needs low > 0");
  if (f.levels < 2) throw std::invalid_argument("factor '" + f.name + "': levels must be >= 2");
}

const char* scale_name(Scale s) { return s == Scale::log ? "log" : "linear"; }

namespace {
constexpr char kLetters[] = "ABCDEFGHJKLMNOPQRSTUVWXYZ";
}

char factor_letter(int index) { return (index >= 0 && index < max_lettered_factors) ? kLetters[index] : '?'; }

int factor_index(char letter) {
  for (int i = 0; i < max_lettered_factors; ++i)
    if (kLetters[i] == letter) return i;
  return -1;
}

}  // namespace bpmcal::doe
