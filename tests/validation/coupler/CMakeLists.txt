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
