add_executable(fe_unit_tests test_j2.cpp test_rigid_body.cpp test_case_loader.cpp test_solver.cpp
  test_shell_mesh.cpp test_erosion_tie_symmetry.cpp test_metrics.cpp test_history.cpp test_simulation.cpp
  test_program_restart.cpp test_mooring.cpp)
target_link_libraries(fe_unit_tests PRIVATE wavestrike::fe GTest::gtest_main wavestrike::build_flags)
target_compile_definitions(fe_unit_tests PRIVATE WAVESTRIKE_FE_EXE="$<TARGET_FILE:wavestrike-fe>"
  WAVESTRIKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(fe_unit_tests wavestrike-fe)  # test_program_restart runs it
gtest_discover_tests(fe_unit_tests PROPERTIES LABELS unit TIMEOUT 120)
