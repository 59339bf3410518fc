# The fake structure back end (`structure.backend: fake`): prescribed node motion or free point masses,
# for coupling tests and the back-end conformance suite. Runs through the structure back-end runner.
add_executable(wavestrike-fake-fe fake_fe_main.cpp)
target_link_libraries(wavestrike-fake-fe PRIVATE wavestrike::structure wavestrike::coupling wavestrike::common
  nlohmann_json::nlohmann_json fmt::fmt wavestrike::build_flags)
