add_library(wavestrike_common
  src/case_file.cpp
  src/field_output.cpp
  src/restart_file.cpp
  src/run_output.cpp
  src/logging.cpp)
add_library(wavestrike::common ALIAS wavestrike_common)
target_include_directories(wavestrike_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wavestrike_common
  PUBLIC yaml-cpp nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt Eigen3::Eigen
  PRIVATE hdf5::hdf5 wavestrike::build_flags)
target_compile_definitions(wavestrike_common PUBLIC WAVESTRIKE_SCRIPTS_DIR="${WAVESTRIKE_SCRIPTS_DIR}")
