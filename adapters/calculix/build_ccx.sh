#!/bin/sh
# Builds CalculiX ccx 2.20 from Debian's source package with the project's coupling patch, as a library
# for wavestrike-ccx (adapters/calculix/CMakeLists.txt runs this):
#   build_ccx.sh SOURCE_PACKAGE_DIR BUILD_DIR PATCH HOOKS_INCLUDE_DIR FC CC
# The source tree is copied once (timestamps kept, so make rebuilds only what changed); nonlingeo.c is
# the original with nonlingeo.patch applied, redone whenever the patch changes. Flags: Debian's
# (debian/rules of calculix-ccx 2.20-1).
set -eu
src=$1 dst=$2 patch=$3 hooks=$4 fc=$5 cc=$6
if [ ! -f "$dst/.wavestrike-copied" ]; then
  rm -rf "$dst"
  cp -a "$src/ccx_2.20" "$dst"
  touch "$dst/.wavestrike-copied"
fi
cd "$dst/src"
patch -s -o nonlingeo.c.patched "$src/ccx_2.20/src/nonlingeo.c" "$patch"
if cmp -s nonlingeo.c.patched nonlingeo.c; then rm nonlingeo.c.patched; else mv nonlingeo.c.patched nonlingeo.c; fi
cflags="-O2 -Wall -w -I/usr/include/spooles -I$hooks -DARCH=\"Linux\" -DSPOOLES -DARPACK -DMATRIXSTORAGE -DUSE_MT=1"
nice make -s ccx_2.20.a CC="$cc" FC="$fc" CFLAGS="$cflags" FFLAGS="-O2 -w -fallow-argument-mismatch"
# ccx's main becomes ccx_main: wavestrike-ccx runs it on a thread of its own.
if [ ! ccx_main.o -nt ccx_2.20.c ]; then
  $cc -O2 -w -I/usr/include/spooles -I"$hooks" -DARCH=Linux -DSPOOLES -DARPACK -DMATRIXSTORAGE -DUSE_MT=1 \
    -Dmain=ccx_main -c ccx_2.20.c -o ccx_main.o
fi
