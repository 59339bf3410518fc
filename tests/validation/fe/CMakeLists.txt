# Validation of wavestrike-fe: each test runs the real program on a case in cases/ and checks the metrics
# of summary.json against independent references (closed forms, reference CSVs copied into the case folder).
add_executable(fe_validation_tests test_fe_validation.cpp)
target_link_libraries(fe_validation_tests PRIVATE wavestrike::fe GTest::gtest_main wavestrike::build_flags)
target_compile_definitions(fe_validation_tests PRIVATE WAVESTRIKE_FE_EXE="$<TARGET_FILE:wavestrike-fe>"
  WAVESTRIKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" WAVESTRIKE_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out")
add_dependencies(fe_validation_tests wavestrike-fe)
gtest_discover_tests(fe_validation_tests PROPERTIES LABELS validation TIMEOUT 300)
