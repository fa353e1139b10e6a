#!/bin/sh
# sanitizers.sh SRC BUILD: builds anet with AddressSanitizer and
# UndefinedBehaviorSanitizer into BUILD and runs the whole test suite there
# (leaks checked, but for Mesa's own: tests/lsan.supp; any undefined
# behaviour aborts). The test `sanitizers` of the normal suite. ANET_OSMESA
# in the environment (default AUTO) is the CMake option of that name: the
# test passes its own build's, so a build without OSMesa is checked without
# it too.
set -eu
src=$1; build=$2
# -O1: ASan's own advice (its checks are all kept; the suite runs about three
# times as fast as at -O0)
flags="-O1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Debug -DANET_WERROR=ON -DANET_SANITIZED=ON \
    -DANET_OSMESA="${ANET_OSMESA:-AUTO}" \
    -DCMAKE_C_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" > /dev/null
cmake --build "$build" -j2 > "$build.log" 2>&1 || { tail -n 30 "$build.log"; exit 1; }
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
export LSAN_OPTIONS=suppressions=$src/tests/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
cd "$build"
ctest -j2 --output-on-failure
