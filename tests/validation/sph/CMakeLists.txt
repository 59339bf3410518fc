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
# peak/plateau check, which misses its targets: it checks that known shortfall (README), so a crash fails it.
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
                     FIXTURES_REQUIRED sph_dambreak_pressure_2d)
# The first sloshing mode in a closed tank (cases/standing_wave_2d, issue 13): the fluid's own dispersion,
# against omega^2 = g k tanh(k h) (FORMULAS.md 7.1), no paddle or absorber in the way. The limit 1.35 % is the
# flume's wavelength limit (2 %) carried through the dispersion relation: d ln(omega) / d ln(k) = c_g / c =
# 0.694 at kh = 1.298. At h = 2 dp it is met (-1.1 % at dp 0.02, -0.2 % at dp 0.01); at the project's default
# h = 1.3 dp the period is 5 % short at every spacing (-5.2 % at dp 0.02, -4.8 % at dp 0.01): the expected
# failure, matched on the script's own FAIL line so that a crash does not count as it.
foreach(variant case h_1.3dp)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/standing_wave_2d_${variant})
  add_test(NAME sph.validation.StandingWave2D.${variant}.run
           COMMAND ${CMAKE_COMMAND} -E env OMP_NUM_THREADS=2 $<TARGET_FILE:wavestrike-sph>
                   ${PROJECT_SOURCE_DIR}/cases/standing_wave_2d/${variant}.yaml --out ${out} --no-plots)
  add_test(NAME sph.validation.StandingWave2D.${variant}.period
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/standing_wave_analysis.py
                   ${PROJECT_SOURCE_DIR}/cases/standing_wave_2d/${variant}.yaml ${out} --require period_error:0.0135)
  set_tests_properties(sph.validation.StandingWave2D.${variant}.run PROPERTIES LABELS validation TIMEOUT 600
                       FIXTURES_SETUP sph_standing_wave_${variant})
  set_tests_properties(sph.validation.StandingWave2D.${variant}.period PROPERTIES LABELS validation TIMEOUT 120
                       FIXTURES_REQUIRED sph_standing_wave_${variant})
endforeach()
set_tests_properties(sph.validation.StandingWave2D.h_1.3dp.period PROPERTIES
                     PASS_REGULAR_EXPRESSION "check period_error: [^\n]*: FAIL")
# Regular waves in a flume (cases/wave_flume_2d, issue 13) at H/dp = 3, h = 2 dp, alpha = 0.005: one run, then
# the figures of scripts/wave_flume_analysis.py against the issue's thresholds (FORMULAS.md 7.2's recommended
# pass). Period within 1 %, reflection below 10 %, wavelength within 2 % and the height decay below 5 % over
# three wavelengths are met; the height within 5 % at 2-4 L is missed (-7.2 %: the README's table) and is
# the expected failure, matched on the script's own FAIL line (a crash of the analysis does not count).
set(wave_flume_out ${CMAKE_CURRENT_BINARY_DIR}/wave_flume_2d_dp_0.02)
add_test(NAME sph.validation.WaveFlume2D.run
         COMMAND ${CMAKE_COMMAND} -E env OMP_NUM_THREADS=2 $<TARGET_FILE:wavestrike-sph>
                 ${PROJECT_SOURCE_DIR}/cases/wave_flume_2d/dp_0.02.yaml --out ${wave_flume_out} --no-plots)
add_test(NAME sph.validation.WaveFlume2D.period_wavelength_decay_reflection
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/wave_flume_analysis.py
                 ${PROJECT_SOURCE_DIR}/cases/wave_flume_2d/dp_0.02.yaml ${wave_flume_out} --no-plot
                 --require period_error:0.01 --require reflection_coefficient:0.10
                 --require wavelength_error:0.02 --require height_decay:0.05)
add_test(NAME sph.validation.WaveFlume2D.height
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/wave_flume_analysis.py
                 ${PROJECT_SOURCE_DIR}/cases/wave_flume_2d/dp_0.02.yaml ${wave_flume_out} --no-plot
                 --require wave_height_error:0.05)
set_tests_properties(sph.validation.WaveFlume2D.run PROPERTIES LABELS validation_long TIMEOUT 2400
                     FIXTURES_SETUP sph_wave_flume_2d)
set_tests_properties(sph.validation.WaveFlume2D.period_wavelength_decay_reflection PROPERTIES
                     LABELS validation_long TIMEOUT 120 FIXTURES_REQUIRED sph_wave_flume_2d)
set_tests_properties(sph.validation.WaveFlume2D.height PROPERTIES LABELS validation_long
                     TIMEOUT 120 FIXTURES_REQUIRED sph_wave_flume_2d
                     PASS_REGULAR_EXPRESSION "check wave_height_error: [^\n]*: FAIL")
