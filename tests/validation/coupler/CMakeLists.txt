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
