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
# ccx starts a thread for each parallel section (about 28 per explicit increment, even with one cpu), and
# creating and joining them costs more than a small model's increment (perf: most of its time in the
# kernel's clone and page faults). wavestrike-ccx runs ccx with one cpu on a thread of its own, so
# pthread_create/pthread_join of ccx's C files are renamed to wavestrike-ccx's, which run the worker on the
# calling thread (ccx_backend.cpp: the same arithmetic in the same order; ccx's workers never wait on
# each other: no barrier or condition variable in its sources). Changing this line recompiles those files.
threads="-Dpthread_create=wavestrike_ccx_pthread_create -Dpthread_join=wavestrike_ccx_pthread_join"
cflags="-O2 -Wall -w -I/usr/include/spooles -I$hooks -DARCH=\"Linux\" -DSPOOLES -DARPACK -DMATRIXSTORAGE -DUSE_MT=1 $threads"
if [ "$(cat .wavestrike-cflags 2>/dev/null)" != "$cflags" ]; then
  grep -l pthread_create *.c | xargs touch
  echo "$cflags" > .wavestrike-cflags
fi
nice make -s ccx_2.20.a CC="$cc" FC="$fc" CFLAGS="$cflags" FFLAGS="-O2 -w -fallow-argument-mismatch"
# ccx's main becomes ccx_main: wavestrike-ccx runs it on a thread of its own.
if [ ! ccx_main.o -nt ccx_2.20.c ] || [ ! ccx_main.o -nt .wavestrike-cflags ]; then
  $cc -O2 -w -I/usr/include/spooles -I"$hooks" -DARCH=Linux -DSPOOLES -DARPACK -DMATRIXSTORAGE -DUSE_MT=1 \
    $threads -Dmain=ccx_main -c ccx_2.20.c -o ccx_main.o
fi
