# Validation of wavestrike-sph against independent references (label: validation). Each test runs the
# real program on a case in cases/ and checks the metrics of its summary.json against thresholds that
# live here, in the test, with their source (a loosened case file cannot make these pass).
add_executable(test_sph_validation test_sph_validation.cpp)
target_link_libraries(test_sph_validation PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_sph_validation PRIVATE
  WAVESTRIKE_SPH_PROGRAM="$<TARGET_FILE:wavestrike-sph>"
  WAVESTRIKE_CASES_DIR="${PROJECT_SOURCE_DIR}/cases"
  WAVESTRIKE_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(test_sph_validation wavestrike-sph)
foreach(name Dambreak2D Hydrostatic2D Hydrostatic3D)
  add_test(NAME sph.validation.${name} COMMAND test_sph_validation --gtest_filter=SphValidation.${name})
  set_tests_properties(sph.validation.${name} PROPERTIES LABELS validation TIMEOUT 900)
endforeach()
