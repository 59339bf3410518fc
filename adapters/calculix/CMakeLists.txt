# The CalculiX structure back end (`structure.backend: calculix`, issue 14), to be built from Debian's
# source package of CalculiX ccx 2.20 (scripts/install_dependencies.sh --calculix fetches it into
# /opt/wavestrike/third_party) with the project's coupling patch of nonlingeo.c. See README.md here for
# where it stands: the source fetch is done, the patch and the wavestrike-ccx program are not written yet,
# so nothing is built from the source and the `calculix` back end is not offered by the launcher.
set(WAVESTRIKE_CCX_SOURCE_DIR "/opt/wavestrike/third_party/calculix-ccx-2.20" CACHE PATH
    "Debian's calculix-ccx 2.20 source package, unpacked (apt-get source calculix-ccx)")
if(NOT EXISTS "${WAVESTRIKE_CCX_SOURCE_DIR}/ccx_2.20/src/nonlingeo.c")
  message(STATUS "wavestrike: CalculiX back end skipped: no CalculiX 2.20 source at ${WAVESTRIKE_CCX_SOURCE_DIR} "
                 "(scripts/install_dependencies.sh --calculix fetches it; or -DWAVESTRIKE_CCX_SOURCE_DIR=...)")
  return()
endif()
message(STATUS "wavestrike: CalculiX 2.20 source found at ${WAVESTRIKE_CCX_SOURCE_DIR}; the wavestrike-ccx back end "
               "is not built yet (its coupling patch is not written: adapters/calculix/README.md); "
               "`cmake --build build --target calculix-ccx-upstream` builds the unpatched solver")

# The unpatched solver from that source, with Debian's Makefile and flags (debian/rules), in the build
# folder: the recipe the patched wavestrike-ccx build will use. Not part of `all` (1143 Fortran and C
# files: about 25 min on 2 shared cores).
find_program(WAVESTRIKE_GFORTRAN gfortran)
if(WAVESTRIKE_GFORTRAN)
  set(ccx_build ${CMAKE_CURRENT_BINARY_DIR}/ccx_2.20)
  add_custom_command(
    OUTPUT ${ccx_build}/src/ccx_2.20
    COMMAND ${CMAKE_COMMAND} -E copy_directory ${WAVESTRIKE_CCX_SOURCE_DIR}/ccx_2.20 ${ccx_build}
    COMMAND make -C ${ccx_build}/src ccx_2.20
            "CFLAGS=-O2 -Wall -I/usr/include/spooles -DARCH=\"Linux\" -DSPOOLES -DARPACK -DMATRIXSTORAGE -DUSE_MT=1"
            "FFLAGS=-O2 -fallow-argument-mismatch" FC=${WAVESTRIKE_GFORTRAN}
    COMMENT "Building CalculiX ccx 2.20 from ${WAVESTRIKE_CCX_SOURCE_DIR} (unpatched)"
    VERBATIM)
  add_custom_target(calculix-ccx-upstream DEPENDS ${ccx_build}/src/ccx_2.20)
endif()
