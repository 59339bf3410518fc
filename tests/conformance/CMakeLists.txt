# The structure back-end conformance suite (issue 14, label: conformance): the same tests for every back end
# (test_conformance.cpp: one fixture per back end), each a short coupled job through `wavestrike run` with
# the held-force fluid stand-in wavestrike-conformance-sph. ~7 jobs of 1-3 s per back end.
add_executable(wavestrike-conformance-sph probe_sph_main.cpp)
target_link_libraries(wavestrike-conformance-sph PRIVATE wavestrike::coupling wavestrike::common CLI11::CLI11
  nlohmann_json::nlohmann_json wavestrike::build_flags)

add_executable(conformance_tests test_conformance.cpp)
target_include_directories(conformance_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration/coupler)
target_link_libraries(conformance_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json wavestrike::build_flags)
target_compile_definitions(conformance_tests PRIVATE
  WAVESTRIKE_MPIEXEC="${MPIEXEC_EXECUTABLE}"
  WAVESTRIKE_LAUNCHER_EXE="$<TARGET_FILE:wavestrike>"
  WAVESTRIKE_COUPLER_EXE="$<TARGET_FILE:wavestrike-coupler>"
  WAVESTRIKE_FAKE_SPH_EXE="$<TARGET_FILE:wavestrike-fake-sph>"
  WAVESTRIKE_FAKE_FE_EXE="$<TARGET_FILE:wavestrike-fake-fe>"
  WAVESTRIKE_CONFORMANCE_SPH_EXE="$<TARGET_FILE:wavestrike-conformance-sph>"
  WAVESTRIKE_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/runs")
add_dependencies(conformance_tests wavestrike wavestrike-coupler wavestrike-conformance-sph wavestrike-fe
  wavestrike-fake-fe wavestrike-c-example)
# Each job has the launcher's --timeout 60 (mpirun --timeout).
gtest_discover_tests(conformance_tests PROPERTIES LABELS conformance TIMEOUT 120)
# The CalculiX back end joins the suite where it is built (adapters/calculix: needs Debian's ccx source).
if(TARGET wavestrike-ccx)
  target_compile_definitions(conformance_tests PRIVATE WAVESTRIKE_HAVE_CCX=1)
  add_dependencies(conformance_tests wavestrike-ccx)
else()
  add_test(NAME conformance_calculix_not_built
           COMMAND sh -c "echo 'conformance for calculix skipped: wavestrike-ccx is not built (no CalculiX source; scripts/install_dependencies.sh --calculix)'; exit 77")
  set_tests_properties(conformance_calculix_not_built PROPERTIES LABELS conformance SKIP_RETURN_CODE 77)
endif()
