#pragma once
// The HDF5 fuzz targets' choice of where libhdf5 reads (tests/fuzz/README.md, "The HDF5 targets").
// The product reads a bundle and lists attributes in a forked child (hdf5_isolated_call.hpp),
// whose coverage counters libFuzzer never sees; these targets read in process, so that coverage
// guides the mutations through the reading code. BPMCAL_FUZZ_HDF5_FORK=1 keeps the product's
// child instead (to replay an input as `bpmcal data check` would read it).
#include <cstdlib>
#include <cstring>

#include "engine/geometry/hdf5_isolated_call.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* fork = std::getenv("BPMCAL_FUZZ_HDF5_FORK");
  if (fork == nullptr || std::strcmp(fork, "1") != 0)
    bpmcal::engine::set_hdf5_isolation(bpmcal::engine::Hdf5Isolation::in_process);
  return 0;
}
