#include "engine/contact_lists.hpp"

#include <utility>

namespace bpmcal::engine {

long PairContacts::find(std::uint32_t a, std::uint32_t b) const {
  if (a > b) std::swap(a, b);
  std::size_t lo = 0, hi = i.size();
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (i[mid] < a || (i[mid] == a && j[mid] < b)) lo = mid + 1;
    else hi = mid;
  }
  if (lo < i.size() && i[lo] == a && j[lo] == b) return static_cast<long>(lo);
  return -1;
}

}  // namespace bpmcal::engine
