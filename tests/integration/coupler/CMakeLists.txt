# The coupler against fake participants in one mpirun (label: integration).
add_executable(wavestrike-fake-sph fake_sph_main.cpp)
target_include_directories(wavestrike-fake-sph PRIVATE ${PROJECT_SOURCE_DIR}/adapters/fake_fe)
target_link_libraries(wavestrike-fake-sph PRIVATE wavestrike::coupling wavestrike::common CLI11::CLI11
  nlohmann_json::nlohmann_json wavestrike::build_flags)

# A gtest program of coupled jobs: the programs it starts are compile definitions.
function(wavestrike_job_tests target)
  add_executable(${target} ${ARGN})
  target_link_libraries(${target} PRIVATE wavestrike::common GTest::gtest_main nlohmann_json::nlohmann_json
    wavestrike::build_flags)
  target_compile_definitions(${target} PRIVATE
    WAVESTRIKE_MPIEXEC="${MPIEXEC_EXECUTABLE}"
    WAVESTRIKE_COUPLER_EXE="$<TARGET_FILE:wavestrike-coupler>"
    WAVESTRIKE_FAKE_SPH_EXE="$<TARGET_FILE:wavestrike-fake-sph>"
    WAVESTRIKE_FAKE_FE_EXE="$<TARGET_FILE:wavestrike-fake-fe>"
    WAVESTRIKE_LAUNCHER_EXE="$<TARGET_FILE:wavestrike>"
    WAVESTRIKE_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/runs"
    WAVESTRIKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${target} wavestrike wavestrike-coupler wavestrike-fake-sph wavestrike-fake-fe wavestrike-sph)
endfunction()

# Each test runs one mpirun job (a few seconds at most) with mpirun --timeout 30.
wavestrike_job_tests(coupler_integration_tests test_coupled_job.cpp test_launcher.cpp)
gtest_discover_tests(coupler_integration_tests PROPERTIES LABELS integration TIMEOUT 60)

# The real wavestrike-sph with the fake FE (5-25 s each on 2 cores; the launcher's --timeout is 120 s).
wavestrike_job_tests(coupler_real_sph_tests test_real_sph.cpp)
gtest_discover_tests(coupler_real_sph_tests PROPERTIES LABELS integration TIMEOUT 180)

# Issue 12: particles through a structure, the real SPH and FE (three jobs of 3-15 s on 2 cores).
wavestrike_job_tests(coupler_crossing_tests test_structure_crossing.cpp)
add_dependencies(coupler_crossing_tests wavestrike-fe)
gtest_discover_tests(coupler_crossing_tests PROPERTIES LABELS integration TIMEOUT 180)

# wavestrike sweep on a tiny fluid-only dam break (a 2 x 2 grid of ~1 s runs, resumed twice: ~15-30 s).
wavestrike_job_tests(coupler_sweep_tests test_sweep.cpp)
gtest_discover_tests(coupler_sweep_tests PROPERTIES LABELS integration TIMEOUT 240)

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

# The real SPH and the real FE: a square float of a quarter of the water's density, held at its exact
# equilibrium tilt (26.565 deg) with the heave free, relaxed. Its centre must sit at Archimedes' height
# (the water level from the fluid's own volume) within 0.1 dp, and the fluid's vertical force must be its
# weight within 1 % (a/10, 3 s of relaxation: ~20-40 s). The restoring moment is printed, not checked: it
# carries the known bias of docs/notes/issue-4.md.
add_test(NAME coupled_held_float_rides_at_archimedes_draft
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/float_restoring_moment.py
          --launcher $<TARGET_FILE:wavestrike> --job-timeout 240 --spacings 0.01 --angles 26.565
          --relaxation 3 --average 0.5 --out ${CMAKE_CURRENT_BINARY_DIR}/runs/held_float --check-heave 0.1)
set_tests_properties(coupled_held_float_rides_at_archimedes_draft PROPERTIES LABELS integration TIMEOUT 300)
