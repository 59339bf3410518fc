# Unit tests of the SPH library (wavestrike::sph).
add_executable(test_sph_unit
  test_kernels.cpp
  test_cell_list.cpp
  test_neighbour_gather.cpp
  test_equation_of_state.cpp
  test_solver_conservation.cpp
  test_contact.cpp
  test_crossing.cpp
  test_boundary_particles.cpp
  test_geometry.cpp
  test_thread_tuner.cpp
  test_probes.cpp
  test_simulation.cpp
  test_wave_maker.cpp
  test_decomposition.cpp
  test_mirror.cpp)
target_link_libraries(test_sph_unit PRIVATE wavestrike::sph wavestrike::common GTest::gtest_main
  wavestrike::build_flags)
target_compile_definitions(test_sph_unit PRIVATE WAVESTRIKE_CASES_DIR="${PROJECT_SOURCE_DIR}/cases")
gtest_discover_tests(test_sph_unit
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES LABELS unit ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")

# The rising cylinder's added mass from the SPH alone (prescribed motion; issue 11): about 80 s, so
# validation_long, outside the default suite.
add_executable(test_sph_added_mass test_added_mass.cpp)
target_link_libraries(test_sph_added_mass PRIVATE wavestrike::sph wavestrike::common GTest::gtest_main
  wavestrike::build_flags)
target_compile_definitions(test_sph_added_mass PRIVATE WAVESTRIKE_CASES_DIR="${PROJECT_SOURCE_DIR}/cases")
gtest_discover_tests(test_sph_added_mass
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES LABELS "validation_long" TIMEOUT 1200 ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
