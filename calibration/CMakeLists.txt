# The command-line front end (cli/) is compiled into the executable, so that each subcommand
# file can register itself without a central list; everything else is the bpm_calibration library.
bpmcal_layer(bpm_calibration
  DEPS bpm_engine bpm_doe NLopt::nlopt_cxx Ceres::ceres bpmcal_hdf5 tomlplusplus::tomlplusplus
       CLI11::CLI11 OpenMP::OpenMP_CXX Threads::Threads SQLite::SQLite3 OpenSSL::Crypto MPI::MPI_C
  EXCLUDE "/cli/")
file(GLOB_RECURSE cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(bpmcal ${cli_srcs})
# bpm_reports for `bpmcal report` (reports/ builds on calibration/, so it links here, not into it).
target_link_libraries(bpmcal PRIVATE bpm_calibration bpm_reports bpmcal_options)
set_target_properties(bpmcal PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
