include(Catch)
add_library(bpmcal_catch_main STATIC catch_main.cpp)
target_link_libraries(bpmcal_catch_main PUBLIC Catch2::Catch2)

bpmcal_test_suite(bpm_rng_tests rng bpm_rng)
bpmcal_test_suite(bpm_engine_tests engine bpm_engine bpm_bench)
bpmcal_test_suite(bpm_doe_tests doe bpm_doe)
bpmcal_test_suite(bpm_calibration_tests calibration bpm_calibrate bpm_scene)
bpmcal_test_suite(bpm_reports_tests reports bpm_reports)
set(BPMCAL_TEST_TIMEOUT_bpm_app_tests 1800)
bpmcal_test_suite(bpm_app_tests app bpm_app)

# The thesis replication's own checks (drop counter, order reading, VTK reader, bond centre:
# hand-computed cases; scripts/replicate_thesis.py --self-test). Python 3.11 for tomllib.
find_package(Python3 3.11 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME replicate_thesis_self_test COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/replicate_thesis.py --self-test)
endif()
