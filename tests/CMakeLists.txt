include(Catch)
add_library(bpmcal_catch_main STATIC catch_main.cpp)
target_link_libraries(bpmcal_catch_main PUBLIC Catch2::Catch2)

bpmcal_test_suite(bpm_engine_tests engine bpm_engine bpm_bench)
bpmcal_test_suite(bpm_doe_tests doe bpm_doe)
bpmcal_test_suite(bpm_calibration_tests calibration bpm_calibrate bpm_scene)
bpmcal_test_suite(bpm_reports_tests reports bpm_reports)
bpmcal_test_suite(bpm_app_tests app bpm_app)
