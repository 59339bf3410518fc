# The coupler against fake participants in one mpirun (label: integration).
add_executable(wavestrike-fake-sph fake_sph_main.cpp)
target_include_directories(wavestrike-fake-sph PRIVATE ${PROJECT_SOURCE_DIR}/adapters/fake_fe)
target_link_libraries(wavestrike-fake-sph PRIVATE wavestrike::coupling wavestrike::common CLI11::CLI11
  nlohmann_json::nlohmann_json wavestrike::build_flags)

# One gtest program; each test runs one mpirun job (a few seconds at most) with mpirun --timeout 30.
add_executable(coupler_integration_tests test_coupled_job.cpp test_launcher.cpp)
target_link_libraries(coupler_integration_tests PRIVATE wavestrike::common GTest::gtest_main
  nlohmann_json::nlohmann_json wavestrike::build_flags)
target_compile_definitions(coupler_integration_tests PRIVATE
  WAVESTRIKE_MPIEXEC="${MPIEXEC_EXECUTABLE}"
  WAVESTRIKE_COUPLER_EXE="$<TARGET_FILE:wavestrike-coupler>"
  WAVESTRIKE_FAKE_SPH_EXE="$<TARGET_FILE:wavestrike-fake-sph>"
  WAVESTRIKE_FAKE_FE_EXE="$<TARGET_FILE:wavestrike-fake-fe>"
  WAVESTRIKE_LAUNCHER_EXE="$<TARGET_FILE:wavestrike>"
  WAVESTRIKE_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/runs")
add_dependencies(coupler_integration_tests wavestrike wavestrike-coupler wavestrike-fake-sph wavestrike-fake-fe)
gtest_discover_tests(coupler_integration_tests PROPERTIES LABELS integration TIMEOUT 60)

# wavestrike-coupler --check: validates the coupling section without MPI.
add_test(NAME coupler_check_good_case
  COMMAND wavestrike-coupler --check ${CMAKE_CURRENT_SOURCE_DIR}/cases/fake_coupled.yaml)
set_tests_properties(coupler_check_good_case PROPERTIES LABELS integration TIMEOUT 10
  PASS_REGULAR_EXPRESSION "relaxation: 0.002 s, constraints no_rotation")
add_test(NAME coupler_check_bad_key
  COMMAND wavestrike-coupler --check ${CMAKE_CURRENT_SOURCE_DIR}/cases/bad_coupling_key.yaml)
set_tests_properties(coupler_check_bad_key PROPERTIES LABELS integration TIMEOUT 10 WILL_FAIL TRUE)
add_test(NAME coupler_check_bad_key_message
  COMMAND wavestrike-coupler --check ${CMAKE_CURRENT_SOURCE_DIR}/cases/bad_coupling_key.yaml)
set_tests_properties(coupler_check_bad_key_message PROPERTIES LABELS integration TIMEOUT 10
  PASS_REGULAR_EXPRESSION "bad_coupling_key.yaml:6: key 'coupling.max_nsub': unknown key")
