# Unit tests of the coupling protocol, the schedule arithmetic and the coupler's case section (no MPI).
add_executable(coupler_unit_tests
  test_protocol.cpp
  test_window.cpp
  test_schedule.cpp
  test_coupling_case.cpp
  test_launch_plan.cpp
  test_sweep.cpp)
target_link_libraries(coupler_unit_tests PRIVATE wavestrike::coupler wavestrike::coupling GTest::gtest_main
  wavestrike::build_flags)
gtest_discover_tests(coupler_unit_tests PROPERTIES LABELS unit TIMEOUT 30)
