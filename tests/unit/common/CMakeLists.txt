# Unit tests of the shared library (wavestrike::common). Outputs go under this build folder.
add_executable(test_common
  test_case_file.cpp
  test_run_output.cpp
  test_restart_file.cpp
  test_field_output.cpp
  test_sim_clock.cpp)
target_link_libraries(test_common PRIVATE wavestrike::common hdf5::hdf5 GTest::gtest_main wavestrike::build_flags)
target_compile_definitions(test_common PRIVATE WAVESTRIKE_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out_common")
gtest_discover_tests(test_common WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} PROPERTIES LABELS unit)
