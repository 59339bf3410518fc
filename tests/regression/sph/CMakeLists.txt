# Regression tests of the SPH solver and the wavestrike-sph program.
#  test_sph_determinism: thread-count independence and bitwise restart, in the library and through the program.
#  test_sph_bad_input:   malformed case files and command lines run through the real program (label unit).
#  test_sph_probe_output: probe columns, probes.csv at a probe's own interval, a restart continuing them bitwise.
# The program is passed as WAVESTRIKE_SPH_EXE (environment of the test; the build-time path is the fallback).
# OMP_WAIT_POLICY=PASSIVE: OpenMP threads sleep at barriers instead of spinning (the machine is shared).
set(_sph_exe "$<TARGET_FILE:wavestrike-sph>")

add_executable(test_sph_determinism test_determinism.cpp)
target_link_libraries(test_sph_determinism PRIVATE wavestrike::sph wavestrike::common GTest::gtest_main
  wavestrike::build_flags)
target_compile_definitions(test_sph_determinism PRIVATE WAVESTRIKE_SPH_EXE_DEFAULT="${_sph_exe}"
  WAVESTRIKE_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out_determinism")
add_dependencies(test_sph_determinism wavestrike-sph)
gtest_discover_tests(test_sph_determinism WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES LABELS regression ENVIRONMENT "WAVESTRIKE_SPH_EXE=${_sph_exe}"
    ENVIRONMENT_MODIFICATION "OMP_WAIT_POLICY=set:PASSIVE")

add_executable(test_sph_bad_input test_bad_input.cpp)
target_link_libraries(test_sph_bad_input PRIVATE GTest::gtest_main wavestrike::build_flags)
target_compile_definitions(test_sph_bad_input PRIVATE WAVESTRIKE_SPH_EXE_DEFAULT="${_sph_exe}"
  WAVESTRIKE_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out_bad_input"
  WAVESTRIKE_CASES_DIR="${PROJECT_SOURCE_DIR}/cases")
add_dependencies(test_sph_bad_input wavestrike-sph)
gtest_discover_tests(test_sph_bad_input WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES LABELS unit ENVIRONMENT "WAVESTRIKE_SPH_EXE=${_sph_exe}"
    ENVIRONMENT_MODIFICATION "OMP_WAIT_POLICY=set:PASSIVE")

add_executable(test_sph_run_failure test_run_failure.cpp)
target_link_libraries(test_sph_run_failure PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json wavestrike::build_flags)
target_compile_definitions(test_sph_run_failure PRIVATE WAVESTRIKE_SPH_EXE_DEFAULT="${_sph_exe}"
  WAVESTRIKE_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out_run_failure")
add_dependencies(test_sph_run_failure wavestrike-sph)
gtest_discover_tests(test_sph_run_failure WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES LABELS regression ENVIRONMENT "WAVESTRIKE_SPH_EXE=${_sph_exe}"
    ENVIRONMENT_MODIFICATION "OMP_WAIT_POLICY=set:PASSIVE")

add_executable(test_sph_probe_output test_probe_output.cpp)
target_link_libraries(test_sph_probe_output PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json wavestrike::build_flags)
target_compile_definitions(test_sph_probe_output PRIVATE WAVESTRIKE_SPH_EXE_DEFAULT="${_sph_exe}"
  WAVESTRIKE_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out_probe_output")
add_dependencies(test_sph_probe_output wavestrike-sph)
gtest_discover_tests(test_sph_probe_output WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES LABELS regression ENVIRONMENT "WAVESTRIKE_SPH_EXE=${_sph_exe}"
    ENVIRONMENT_MODIFICATION "OMP_WAIT_POLICY=set:PASSIVE")

# The SPH decomposed over MPI ranks (issue 15): cases/dambreak_2d and cases/dambreak_3d, shortened, on 2 and 4
# ranks x 1 and 2 threads, compared byte for byte (every dataset of restart.h5 and particles.h5, and
# history.csv) with the same steps in one process; the 2D one also restarts across rank counts and must have
# migrated particles between ranks (the 3D one, 60 steps, has not: halo exchange only). Every mpirun
# has --timeout and --oversubscribe (scripts/check_rank_decomposition.py).
foreach(_dim 2d 3d)
  if(_dim STREQUAL "2d")
    set(_steps 800)  # the 4-rank runs migrate particles by then (22 at 800 steps)
    set(_extra --restart --require-migration)
  else()
    set(_steps 60)
    set(_extra)
  endif()
  add_test(NAME sph_rank_decomposition_bitwise_${_dim}
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_rank_decomposition.py
      --sph ${_sph_exe} --mpirun ${MPIEXEC_EXECUTABLE} --case ${PROJECT_SOURCE_DIR}/cases/dambreak_${_dim}/case.yaml
      --out ${CMAKE_CURRENT_BINARY_DIR}/out_rank_decomposition_${_dim} --steps ${_steps} --timeout 100 ${_extra})
  set_tests_properties(sph_rank_decomposition_bitwise_${_dim} PROPERTIES LABELS integration TIMEOUT 240
    PROCESSORS 2)
endforeach()
# The same for cases/wave_flume_2d on 2 ranks x 1 thread, 130 steps: a moving wall (the piston wave maker,
# held on every rank), wave-gauge probes (sampled on rank 0's gathered state at t = 0.02 s) and a damping zone.
add_test(NAME sph_rank_decomposition_bitwise_wave_flume
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_rank_decomposition.py
    --sph ${_sph_exe} --mpirun ${MPIEXEC_EXECUTABLE} --case ${PROJECT_SOURCE_DIR}/cases/wave_flume_2d/case.yaml
    --out ${CMAKE_CURRENT_BINARY_DIR}/out_rank_decomposition_wave_flume --steps 130 --ranks 2 --threads 1 --timeout 100)
set_tests_properties(sph_rank_decomposition_bitwise_wave_flume PROPERTIES LABELS integration TIMEOUT 240 PROCESSORS 2)
# Dynamic relaxation decomposed (kinetic energy summed on rank 0 from the gathered state): relaxed.h5 too.
add_test(NAME sph_rank_decomposition_bitwise_relaxation
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_rank_decomposition.py
    --sph ${_sph_exe} --mpirun ${MPIEXEC_EXECUTABLE} --case ${CMAKE_CURRENT_SOURCE_DIR}/decomposition_relaxed_2d.yaml
    --out ${CMAKE_CURRENT_BINARY_DIR}/out_rank_decomposition_relaxation --steps 40 --ranks 2 3 --threads 1 --timeout 100)
set_tests_properties(sph_rank_decomposition_bitwise_relaxation PROPERTIES LABELS integration TIMEOUT 240 PROCESSORS 2)

# Coupled jobs with the SPH decomposed (issue 15): tests/regression/sph/decomposition_float_2d.yaml (a small
# float_square_half: coupled relaxation, then the released float) through the launcher with 1, 2 and 4 SPH
# ranks, compared byte for byte (fe/history.csv: the motion the sent node forces drove; sph/history.csv with the
# contact force, work and crossing columns; sph/particles.h5, relaxed.h5, restart.h5), with the contact
# potential and with the structure as boundary particles; and a job stopped at half time by one process,
# resumed by one process and by 2 ranks (scripts/check_coupled_rank_decomposition.py; every job has the
# launcher's --timeout).
# Each job takes ~12 s of coupled loop and start-up and the FE's plot at load 11 (~38 s at load 20): the
# boundary-particle test runs 1 and 2 ranks only, and the resume test is in validation_long.
foreach(_interface contact_potential boundary_particles)
  if(_interface STREQUAL "contact_potential")
    set(_ranks 2 4)
  else()
    set(_ranks 2)
  endif()
  add_test(NAME sph_rank_decomposition_coupled_${_interface}
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_coupled_rank_decomposition.py
      --launcher $<TARGET_FILE:wavestrike> --case ${CMAKE_CURRENT_SOURCE_DIR}/decomposition_float_2d.yaml
      --out ${CMAKE_CURRENT_BINARY_DIR}/out_rank_decomposition_coupled_${_interface} --ranks ${_ranks}
      --interface ${_interface} --timeout 120)
  set_tests_properties(sph_rank_decomposition_coupled_${_interface} PROPERTIES LABELS integration TIMEOUT 400
    PROCESSORS 2)
endforeach()
add_test(NAME sph_rank_decomposition_coupled_resume
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_coupled_rank_decomposition.py
    --launcher $<TARGET_FILE:wavestrike> --case ${CMAKE_CURRENT_SOURCE_DIR}/decomposition_float_2d.yaml
    --out ${CMAKE_CURRENT_BINARY_DIR}/out_rank_decomposition_coupled_resume --ranks --resume 2 --timeout 120)
set_tests_properties(sph_rank_decomposition_coupled_resume PROPERTIES LABELS validation_long TIMEOUT 400 PROCESSORS 2)
