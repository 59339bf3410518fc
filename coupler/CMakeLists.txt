# coupler/: the coupler library (case section, schedule, run loop), the wavestrike-coupler program and
# the `wavestrike` launcher. Every program of a job is put in ${CMAKE_BINARY_DIR}/bin by the top-level
# CMakeLists, because the launcher finds its sibling programs next to itself.
add_library(wavestrike_coupler
  src/coupling_case.cpp
  src/schedule.cpp
  src/coupler.cpp
  src/launch_plan.cpp
  src/run_summary.cpp
  src/sweep.cpp
  src/sweep_driver.cpp)
add_library(wavestrike::coupler ALIAS wavestrike_coupler)
target_include_directories(wavestrike_coupler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wavestrike_coupler
  PUBLIC wavestrike::common wavestrike::coupling
  PRIVATE fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json wavestrike::build_flags)

add_executable(wavestrike-coupler src/coupler_main.cpp)
target_link_libraries(wavestrike-coupler PRIVATE wavestrike::coupler CLI11::CLI11 wavestrike::build_flags)

add_executable(wavestrike src/launcher_main.cpp src/sweep_cli.cpp)
target_link_libraries(wavestrike PRIVATE wavestrike::coupler CLI11::CLI11 nlohmann_json::nlohmann_json
  wavestrike::build_flags)
# `wavestrike sweep` draws sweep.png with this script (--plot-script overrides it).
target_compile_definitions(wavestrike PRIVATE WAVESTRIKE_PLOT_SWEEP_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot_sweep.py")

if(WAVESTRIKE_BUILD_BENCHMARKS)
  # One hop of the coupling link, spinning or sleeping (docs/notes/issue-10.md, the overhead figures).
  add_executable(wavestrike-link-bench bench/link_hop_bench.cpp)
  target_link_libraries(wavestrike-link-bench PRIVATE wavestrike::coupling CLI11::CLI11 wavestrike::build_flags)
endif()
