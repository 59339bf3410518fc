# fe/: the explicit finite element library (wavestrike::fe) and the wavestrike-fe program.
add_library(wavestrike_fe
  src/contact/seabed.cpp
  src/io/case_loader.cpp
  src/io/gmsh.cpp
  src/io/history.cpp
  src/io/field_frames.cpp
  src/io/probes.cpp
  src/io/program.cpp
  src/materials/j2.cpp
  src/elements/truss.cpp
  src/elements/beam2d.cpp
  src/elements/shell_bt.cpp
  src/rigid/rigid_body.cpp
  src/model_builder.cpp
  src/simulation.cpp
  src/solver.cpp)
add_library(wavestrike::fe ALIAS wavestrike_fe)
target_include_directories(wavestrike_fe PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wavestrike_fe
  PUBLIC wavestrike::common Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE CLI11::CLI11 wavestrike::build_flags)

# The program alone links the coupling client (coupled_run.cpp): the FE library never sees MPI.
add_executable(wavestrike-fe main.cpp coupled_run.cpp)
target_link_libraries(wavestrike-fe PRIVATE wavestrike::fe wavestrike::structure wavestrike::build_flags)

if(WAVESTRIKE_BUILD_BENCHMARKS)
  add_executable(wavestrike-fe-bench bench/bench_shells.cpp)
  target_link_libraries(wavestrike-fe-bench PRIVATE wavestrike::fe CLI11::CLI11 wavestrike::build_flags)
endif()
