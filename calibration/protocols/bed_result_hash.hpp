#pragma once
// A fingerprint of a bed test's result: FNV-1a over the bytes of its numbers (samples, t10 curve,
// product, fragments). Equal hashes on 1 and N threads are the determinism check of `bpmcal
// bench bed` and of the tests.
#include <cstdint>

#include "calibration/protocols/bed_protocol.hpp"

namespace bpmcal::calib {

std::uint64_t bed_result_hash(const BedResult& r);

}  // namespace bpmcal::calib
