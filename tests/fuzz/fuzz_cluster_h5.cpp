// libFuzzer target: a cluster HDF5 file (read_cluster_h5).
// The same call as parsers().at("cluster_h5") in fuzz_parsers.hpp (which the normal suite's corpus test
// runs), repeated here so that this target links only the layer it fuzzes. It reads in process
// (fuzz_hdf5_in_process.hpp), where the product forks.
#include "tests/fuzz/fuzz_hdf5_in_process.hpp"
#include "tests/fuzz/fuzz_input.hpp"
#include "engine/geometry/cluster_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  return bpmcal::fuzz::run_parser([&] {
    bpmcal::engine::read_cluster_h5(bpmcal::fuzz::write_input("cluster.h5", bytes));
  });
}
