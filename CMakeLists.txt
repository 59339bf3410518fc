cmake_minimum_required(VERSION 3.25)
project(wavestrike VERSION 0.1.0 LANGUAGES C CXX)

# Project-prefixed options (CONVENTIONS.md).
option(WAVESTRIKE_BUILD_TESTS "Build the GoogleTest unit, regression and validation tests" ON)
option(WAVESTRIKE_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(WAVESTRIKE_ENABLE_ASAN "Build with AddressSanitizer and UBSan" OFF)
option(WAVESTRIKE_NATIVE "Compile for the host CPU (-march=native)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Every dependency through find_package and imported targets, all from Debian's packages.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)

# Compiler warnings and optimisation, as a usage-requirement target rather than global flags.
add_library(wavestrike_build_flags INTERFACE)
target_compile_options(wavestrike_build_flags INTERFACE -Wall -Wextra -Wpedantic
  $<$<CONFIG:Release>:-O3> $<$<CONFIG:RelWithDebInfo>:-O2>
  # sqrt without errno (lets the pair loops use the vector square root) and FMA contraction; neither
  # changes results between thread counts, since every thread runs the same instructions.
  -fno-math-errno -ffp-contract=fast)
if(WAVESTRIKE_NATIVE)
  target_compile_options(wavestrike_build_flags INTERFACE -march=native)
endif()
if(WAVESTRIKE_ENABLE_ASAN)
  target_compile_options(wavestrike_build_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(wavestrike_build_flags INTERFACE -fsanitize=address,undefined)
endif()
add_library(wavestrike::build_flags ALIAS wavestrike_build_flags)

# All programs side by side in build/bin: the `wavestrike` launcher finds the programs of a coupled job
# (coupler, sph, fe back ends) next to itself, as in an installed bin/.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

set(WAVESTRIKE_SCRIPTS_DIR "${PROJECT_SOURCE_DIR}/scripts")

add_subdirectory(adapters)
add_subdirectory(sph)
add_subdirectory(fe)
add_subdirectory(coupler)

if(WAVESTRIKE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
