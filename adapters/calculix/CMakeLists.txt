# The CalculiX structure back end (`structure.backend: calculix`, issue 14): wavestrike-ccx, CalculiX ccx
# 2.20 built from Debian's source package (scripts/install_dependencies.sh --calculix fetches it into
# /opt/wavestrike/third_party) with the project's coupling patch of nonlingeo.c (nonlingeo.patch, hooks in
# wavestrike_ccx_hooks.h, implemented in ccx_backend.cpp). Without the source (or gfortran, SPOOLES,
# ARPACK, LAPACK) the back end is skipped with a message and the rest of the build is unchanged.
set(WAVESTRIKE_CCX_SOURCE_DIR "/opt/wavestrike/third_party/calculix-ccx-2.20" CACHE PATH
    "Debian's calculix-ccx 2.20 source package, unpacked (apt-get source calculix-ccx)")
option(WAVESTRIKE_CALCULIX "Build the CalculiX back end wavestrike-ccx when its source is there" ON)
if(NOT WAVESTRIKE_CALCULIX)
  message(STATUS "wavestrike: CalculiX back end skipped: WAVESTRIKE_CALCULIX is OFF")
  return()
endif()
if(NOT EXISTS "${WAVESTRIKE_CCX_SOURCE_DIR}/ccx_2.20/src/nonlingeo.c")
  message(STATUS "wavestrike: CalculiX back end skipped: no CalculiX 2.20 source at ${WAVESTRIKE_CCX_SOURCE_DIR} "
                 "(scripts/install_dependencies.sh --calculix fetches it; or -DWAVESTRIKE_CCX_SOURCE_DIR=...)")
  return()
endif()
find_program(WAVESTRIKE_GFORTRAN gfortran)
find_program(WAVESTRIKE_PATCH patch)
find_library(WAVESTRIKE_SPOOLES spooles)
find_library(WAVESTRIKE_ARPACK arpack)
find_package(LAPACK QUIET)
find_package(OpenMP QUIET COMPONENTS C)
foreach(need WAVESTRIKE_GFORTRAN WAVESTRIKE_PATCH WAVESTRIKE_SPOOLES WAVESTRIKE_ARPACK)
  if(NOT ${need})
    message(STATUS "wavestrike: CalculiX back end skipped: ${need} not found "
                   "(scripts/install_dependencies.sh --calculix installs CalculiX's build dependencies)")
    return()
  endif()
endforeach()
if(NOT LAPACK_FOUND OR NOT EXISTS /usr/include/spooles/SPOOLES.h)
  message(STATUS "wavestrike: CalculiX back end skipped: LAPACK or the SPOOLES headers (/usr/include/spooles) not found")
  return()
endif()
message(STATUS "wavestrike: CalculiX back end wavestrike-ccx: from ${WAVESTRIKE_CCX_SOURCE_DIR} with nonlingeo.patch "
               "(the first build compiles ccx's 1143 files: about 25 min on 2 shared cores)")

set(ccx_build ${CMAKE_CURRENT_BINARY_DIR}/ccx_2.20)
add_custom_command(
  OUTPUT ${ccx_build}/src/ccx_2.20.a ${ccx_build}/src/ccx_main.o
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/build_ccx.sh ${WAVESTRIKE_CCX_SOURCE_DIR} ${ccx_build}
          ${CMAKE_CURRENT_SOURCE_DIR}/nonlingeo.patch ${CMAKE_CURRENT_SOURCE_DIR} ${WAVESTRIKE_GFORTRAN} ${CMAKE_C_COMPILER}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/build_ccx.sh ${CMAKE_CURRENT_SOURCE_DIR}/nonlingeo.patch
          ${CMAKE_CURRENT_SOURCE_DIR}/wavestrike_ccx_hooks.h
  COMMENT "Building CalculiX ccx 2.20 with the coupling patch (nonlingeo.patch)"
  VERBATIM)
add_custom_target(calculix-ccx-lib DEPENDS ${ccx_build}/src/ccx_2.20.a ${ccx_build}/src/ccx_main.o)

add_executable(wavestrike-ccx ccx_backend.cpp)
add_dependencies(wavestrike-ccx calculix-ccx-lib)
target_include_directories(wavestrike-ccx PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wavestrike-ccx PRIVATE wavestrike::structure wavestrike::coupling wavestrike::common
  nlohmann_json::nlohmann_json fmt::fmt wavestrike::build_flags
  ${ccx_build}/src/ccx_main.o ${ccx_build}/src/ccx_2.20.a ${WAVESTRIKE_SPOOLES} ${WAVESTRIKE_ARPACK} ${LAPACK_LIBRARIES}
  gfortran pthread m)
if(OpenMP_C_FOUND)
  target_link_libraries(wavestrike-ccx PRIVATE OpenMP::OpenMP_C)
endif()
