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
# The held-tilt moment itself against Archimedes' zero (issue 11), a/10, both interface models. The limit
# 0.006 N m/m: Archimedes' moment falls by 0.0028-0.0031 N m per degree of tilt near 26.565 deg, so a
# moment within 0.006 at the exact equilibrium puts the model's static equilibrium within about 2 deg of
# it, the case's +-2 deg band. With boundary particles (the body in the fluid's sums): -0.0008 measured.
# 46 s of wall at a load of 5 on 2 cores, 3-4x that at a load of 10: both carry validation_long (outside the
# default suite; `ctest -R held_float_moment` runs them).
# With the contact potential: +0.024 (docs/notes/issue-4.md, issue-11.md): a known shortfall, checked as
# such (--expect-moment-miss: the test fails if the run fails or if the moment comes within the limit).
add_test(NAME coupled_held_float_moment_boundary_particles
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/float_restoring_moment.py
          --launcher $<TARGET_FILE:wavestrike> --job-timeout 800 --spacings 0.01 --angles 26.565
          --relaxation 3 --average 0.5 --interface boundary_particles
          --out ${CMAKE_CURRENT_BINARY_DIR}/runs/held_float_bp --check-moment 0.006 --check-heave 0.1)
set_tests_properties(coupled_held_float_moment_boundary_particles PROPERTIES LABELS "integration;validation_long"
  TIMEOUT 900)
add_test(NAME coupled_held_float_moment_contact_potential
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/float_restoring_moment.py
          --launcher $<TARGET_FILE:wavestrike> --job-timeout 800 --spacings 0.01 --angles 26.565
          --relaxation 3 --average 0.5 --interface contact_potential
          --out ${CMAKE_CURRENT_BINARY_DIR}/runs/held_float_cp --check-moment 0.006 --expect-moment-miss)
set_tests_properties(coupled_held_float_moment_contact_potential PROPERTIES LABELS "integration;validation_long"
  TIMEOUT 900)
