// libFuzzer target: the HDF5 bundle of a data set (read_hdf5_bundle).
// The same call as parsers().at("hdf5_bundle") in fuzz_parsers.hpp (which the normal suite's corpus test
// runs), repeated here so that this target links only the layer it fuzzes. It reads in process
// (fuzz_hdf5_in_process.hpp), where the product forks.
#include "tests/fuzz/fuzz_hdf5_in_process.hpp"
#include "tests/fuzz/fuzz_input.hpp"
#include "calibration/labdata/hdf5_bundle.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  return bpmcal::fuzz::run_parser([&] {
    bpmcal::calib::read_hdf5_bundle(bpmcal::fuzz::write_input("bundle.h5", bytes));
  });
}
