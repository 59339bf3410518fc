# wavestrike::coupling: the participant-side coupling client (the plugin an SPH or FE program links
# to) and the protocol/transport the coupler program shares with it.
add_library(wavestrike_coupling
  src/window.cpp
  src/protocol.cpp
  src/job.cpp
  src/link.cpp
  src/participant.cpp)
add_library(wavestrike::coupling ALIAS wavestrike_coupling)
target_include_directories(wavestrike_coupling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# MPI is PUBLIC only because the mpi/ headers (for the coupler and program mains) need <mpi.h>;
# participant.hpp itself has no MPI types.
target_link_libraries(wavestrike_coupling
  PUBLIC wavestrike::common MPI::MPI_CXX
  PRIVATE fmt::fmt wavestrike::build_flags)
