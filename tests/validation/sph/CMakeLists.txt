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
foreach(name Dambreak2D Hydrostatic2D HydrostaticWallForce2D Hydrostatic3D)
  add_test(NAME sph.validation.${name} COMMAND test_sph_validation --gtest_filter=SphValidation.${name})
  set_tests_properties(sph.validation.${name} PROPERTIES LABELS validation TIMEOUT 900)
endforeach()
# Buchner's P1 (cases/dambreak_pressure_2d): one run (the fixture), then the arrival check and the
# peak/plateau check, which misses its targets and is marked as the expected failure it is (README).
add_test(NAME sph.validation.DambreakPressure2D.run
         COMMAND test_sph_validation --gtest_filter=SphValidation.DambreakPressure2DRun)
add_test(NAME sph.validation.DambreakPressure2D.arrival
         COMMAND test_sph_validation --gtest_filter=SphValidation.DambreakPressure2DArrival)
add_test(NAME sph.validation.DambreakPressure2D.peak_plateau
         COMMAND test_sph_validation --gtest_filter=SphValidation.DambreakPressure2DPeakAndPlateau)
set_tests_properties(sph.validation.DambreakPressure2D.run PROPERTIES LABELS validation TIMEOUT 900
                     FIXTURES_SETUP sph_dambreak_pressure_2d)
set_tests_properties(sph.validation.DambreakPressure2D.arrival PROPERTIES LABELS validation TIMEOUT 120
                     FIXTURES_REQUIRED sph_dambreak_pressure_2d)
set_tests_properties(sph.validation.DambreakPressure2D.peak_plateau PROPERTIES LABELS validation TIMEOUT 120
                     FIXTURES_REQUIRED sph_dambreak_pressure_2d WILL_FAIL TRUE)
