# Coupled validation cases (issue 4): minutes to tens of minutes each on 2 cores, so they carry the
# opt-in label `validation_long` and the default test preset leaves them out. Run them with
# `ctest --preset validation-long` (or `ctest --test-dir build -L validation_long`).
foreach(case float_square_half float_square_quarter float_rectangle rising_cylinder/dp_0.100 rising_cylinder/dp_0.050
             rising_cylinder/dp_0.025)
  if(case MATCHES "/")
    set(file ${PROJECT_SOURCE_DIR}/cases/${case}.yaml)
  else()
    set(file ${PROJECT_SOURCE_DIR}/cases/${case}/case.yaml)
  endif()
  string(REPLACE "/" "_" name ${case})
  add_test(NAME coupled_${name}
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_case_metrics.py $<TARGET_FILE:wavestrike> ${file}
            ${CMAKE_CURRENT_BINARY_DIR}/runs/${name})
  set_tests_properties(coupled_${name} PROPERTIES LABELS validation_long TIMEOUT 5400 RUN_SERIAL TRUE)
endforeach()

# The same cases with the structure as boundary particles in the fluid's sums (issue 11; each copy
# differs from its case only in `interface: boundary_particles`). The rising cylinder's copies miss the
# case's 2.2-2.7 m/s band from above (dp 0.1: 3.274 m/s, docs/notes/issue-11.md): expected failures.
# float_square_quarter's copy met both metrics in issue 11's session (64.09 deg); the half square's and the
# rectangle's copies were not run: their outcome is unmeasured.
foreach(case float_square_half/case_boundary_particles float_square_quarter/case_boundary_particles
             float_rectangle/case_boundary_particles rising_cylinder/dp_0.100_boundary_particles
             rising_cylinder/dp_0.050_boundary_particles rising_cylinder/dp_0.025_boundary_particles)
  string(REPLACE "/" "_" name ${case})
  add_test(NAME coupled_${name}
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_case_metrics.py $<TARGET_FILE:wavestrike>
            ${PROJECT_SOURCE_DIR}/cases/${case}.yaml ${CMAKE_CURRENT_BINARY_DIR}/runs/${name})
  set_tests_properties(coupled_${name} PROPERTIES LABELS validation_long TIMEOUT 5400 RUN_SERIAL TRUE)
  if(case MATCHES "rising_cylinder")
    set_tests_properties(coupled_${name} PROPERTIES WILL_FAIL TRUE)
  endif()
endforeach()

# The rising cylinder's initial acceleration (mean over 0.1-0.3 s after release) against the potential-flow
# a0 = 2.116 m/s^2 of scripts/rising_cylinder_added_mass.py, within 5 % (issue 11), both interface models,
# on the runs of the tests above. Measured at dp 0.1: -43.6 % (contact potential), -24.6 % (boundary
# particles): known shortfalls, checked as such (--expect-miss: the test fails if a run is missing or if
# the start comes within 5 %).
foreach(case rising_cylinder/dp_0.100 rising_cylinder/dp_0.100_boundary_particles)
  string(REPLACE "/" "_" name ${case})
  add_test(NAME coupled_${name}_initial_acceleration
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/rising_cylinder_added_mass.py --check-initial 0.05 --expect-miss
            --history ${CMAKE_CURRENT_BINARY_DIR}/runs/${name}/fe/history.csv)
  set_tests_properties(coupled_${name}_initial_acceleration PROPERTIES LABELS validation_long TIMEOUT 600
    DEPENDS coupled_${name})
endforeach()

# The README's quickstart case (issue 10): the Antoci et al. (2007) rubber gate, about 30 s on 2 cores.
# Thresholds in scripts/check_elastic_gate.py (tip_ux_peak in 38-50 mm, RMS error <= 12 mm against the
# experiment's CSV, recomputed from fe/history.csv). It misses both by a few tenths of a millimetre
# (cases/elastic_gate_2d/README.md): an expected failure that checks the shortfall (--expect-miss), and
# fails when the targets are met or when the peak leaves 10 % of the published SPH-FEM result.
add_test(NAME coupled_elastic_gate_2d
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_elastic_gate.py $<TARGET_FILE:wavestrike>
          ${PROJECT_SOURCE_DIR}/cases/elastic_gate_2d/case.yaml ${CMAKE_CURRENT_BINARY_DIR}/runs/elastic_gate_2d
          --job-timeout 300 --expect-miss)
set_tests_properties(coupled_elastic_gate_2d PROPERTIES LABELS validation TIMEOUT 420 RUN_SERIAL TRUE)
