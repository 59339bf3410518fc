# wavestrike::structure: the structure back-end seam (include/wavestrike/structure/backend.hpp, C: backend.h)
# and the one runner every back-end program uses (command line, coupling loop, restart names, --check).
add_library(wavestrike_structure
  src/runner.cpp
  src/c_backend.cpp)
add_library(wavestrike::structure ALIAS wavestrike_structure)
target_include_directories(wavestrike_structure PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wavestrike_structure
  PUBLIC wavestrike::coupling wavestrike::common nlohmann_json::nlohmann_json
  PRIVATE CLI11::CLI11 fmt::fmt wavestrike::build_flags)

# The minimal C back end (examples/point_masses.c): free point masses under the held forces and gravity,
# the C interface's documented example; the conformance suite runs it as `structure.backend: c_example`.
add_executable(wavestrike-c-example examples/point_masses.c)
set_target_properties(wavestrike-c-example PROPERTIES LINKER_LANGUAGE CXX)
target_link_libraries(wavestrike-c-example PRIVATE wavestrike::structure)
