# The fake structure back end (`structure.backend: fake`): prescribed node motion, for coupling tests.
add_executable(wavestrike-fake-fe fake_fe_main.cpp)
target_link_libraries(wavestrike-fake-fe PRIVATE wavestrike::coupling wavestrike::common CLI11::CLI11
  nlohmann_json::nlohmann_json wavestrike::build_flags)
