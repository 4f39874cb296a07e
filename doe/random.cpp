#include "doe/random.hpp"

namespace bpmcal::doe {

std::uint64_t Rng::below(std::uint64_t n) {
  if (n <= 1) return 0;
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;  // draws >= limit would bias
  std::uint64_t r;
  do r = engine_(); while (r >= limit);
  return r % n;
}

}  // namespace bpmcal::doe
