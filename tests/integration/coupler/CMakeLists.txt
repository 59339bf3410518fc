# The coupler against fake participants in one mpirun (label: integration).
add_executable(wavestrike-fake-sph fake_sph_main.cpp)
target_include_directories(wavestrike-fake-sph PRIVATE ${PROJECT_SOURCE_DIR}/adapters/fake_fe)
target_link_libraries(wavestrike-fake-sph PRIVATE wavestrike::coupling wavestrike::common CLI11::CLI11
  nlohmann_json::nlohmann_json wavestrike::build_flags)
