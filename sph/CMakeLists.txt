# The SPH library (wavestrike::sph) and the standalone program wavestrike-sph.
add_library(wavestrike_sph
  src/analysis.cpp
  src/boundary_particles.cpp
  src/case_config.cpp
  src/cell_list.cpp
  src/contact.cpp
  src/crossing.cpp
  src/decomposition.cpp
  src/geometry.cpp
  src/mirror.cpp
  src/particle_frame.cpp
  src/probes.cpp
  src/restart_io.cpp
  src/run.cpp
  src/simulation.cpp
  src/solver.cpp
  src/thread_tuner.cpp
  src/wave_maker.cpp)
add_library(wavestrike::sph ALIAS wavestrike_sph)
target_include_directories(wavestrike_sph PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wavestrike_sph PUBLIC wavestrike::common Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE wavestrike::build_flags)

# The program alone links the coupling client (coupled_run.cpp) and MPI (distributed_run.cpp, the decomposed
# fluid-only run): the SPH library never sees MPI.
add_executable(wavestrike-sph main.cpp coupled_run.cpp distributed_run.cpp)
target_link_libraries(wavestrike-sph PRIVATE wavestrike::sph wavestrike::coupling CLI11::CLI11 wavestrike::build_flags)

if(WAVESTRIKE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
