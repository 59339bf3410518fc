# Tests are grouped by kind, then by component:
#   tests/unit/<component>/        GoogleTest unit tests (label: unit)
#   tests/regression/<component>/  runs of real cases compared with references (label: regression)
#   tests/validation/<component>/  validation cases against independent references (label: validation)
#   tests/integration/<component>/ multi-process MPI tests (label: integration)
# Each component folder owns its CMakeLists.txt; a folder that does not exist yet is skipped.
include(GoogleTest)
foreach(kind unit regression validation integration)
  foreach(component common sph fe coupler scripts)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${kind}/${component}/CMakeLists.txt)
      add_subdirectory(${kind}/${component})
    endif()
  endforeach()
endforeach()
