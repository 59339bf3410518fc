# Unit tests of the post-processing scripts (Debian's /usr/bin/python3 with numpy, scipy, matplotlib).
add_test(NAME scripts_cfc_filter
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_cfc_filter.py ${PROJECT_SOURCE_DIR}/scripts
          ${CMAKE_CURRENT_BINARY_DIR}/cfc_filter)
set_tests_properties(scripts_cfc_filter PROPERTIES LABELS unit TIMEOUT 120)
