# adapters/ holds what every participant program links to:
#   common/   the one small shared library (case loading, HDF5/XDMF, summary/history writers, logging)
#   coupling/ the participant-side coupling client (the plugin an FE or SPH program links to)
add_subdirectory(common)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/coupling/CMakeLists.txt)
  add_subdirectory(coupling)
endif()
# structure/ the structure back-end seam (C++ and C) and its runner; every FE back-end program links it
add_subdirectory(structure)
# fake_fe/ the `fake` structure back end (prescribed motion) used by the coupling tests
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fake_fe/CMakeLists.txt)
  add_subdirectory(fake_fe)
endif()
# calculix/ the CalculiX back end (built from Debian's ccx source when present; skipped with a message otherwise)
add_subdirectory(calculix)
