#pragma once
// Bit-reproducible random numbers: std::mt19937_64 is specified exactly by the standard, but
// the std::*_distribution algorithms are not, so the transformations are written here.
#include <cstdint>
#include <random>
#include <vector>

namespace bpmcal::doe {

class Rng {
public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  // Uniform on [0, 1) from the top 53 bits of one draw.
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform integer in [0, n) without modulo bias (rejection of the incomplete top range).
  std::uint64_t below(std::uint64_t n);
  // Fisher-Yates shuffle (Knuth, TAOCP vol. 2, Algorithm P).
  template <class T>
  void shuffle(std::vector<T>& v) {
    for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[below(i)]);
  }

private:
  std::mt19937_64 engine_;
};

}  // namespace bpmcal::doe
