#!/bin/sh
# egl_only.sh [--all] [SRC [BUILD]]: CI's second pass (.ci/run, after the
# README's command): anet built without OSMesa, as on a distribution whose
# Mesa no longer ships it (Mesa 25.1 removed it), and its test suite run, so
# that the EGL-only build is tested, not assumed (docs/ci.md).
#
# 1. Configures BUILD (default SRC/build-egl) with -DANET_OSMESA=OFF and
#    warnings as errors, and builds it.
# 2. Checks that it has nothing of OSMesa: CMake never asked pkg-config for
#    it (no OSMESA_ entry in the cache), no object read GL/osmesa.h, the
#    binary does not load libOSMesa (ldd), and `anet --version` lists egl
#    alone, as the default. And the automatic choice: with osmesa.pc hidden
#    from pkg-config, the default ANET_OSMESA=AUTO configures an EGL-only
#    build and ANET_OSMESA=ON refuses to configure.
# 3. Runs every test (ctest -j, with the output of failures) but
#    cli_fuzz_short, which --all adds: the fuzz targets (the scene, PNG and
#    checkpoint readers) draw nothing, so their build here runs the same
#    code on the same inputs as in the first pass, which ran them, for 3.5
#    to 5 minutes of this 2-core machine. The tests of OSMesa itself (ctest
#    label osmesa) say that this build has none and ctest reports them as
#    skipped; this checks that exactly those were skipped and prints each
#    one's reason. Every other test runs on EGL.
# Exits non-zero on any failure; prints how long each step took.
set -u
all=0
if [ "${1:-}" = --all ]; then all=1; shift; fi
src=$(cd "${1:-$(dirname "$0")/..}" && pwd)
build=${2:-$src/build-egl}
jobs=$(nproc)
fail() { echo "egl_only.sh: $*" >&2; exit 1; }
now() { date +%s; }
t0=$(now)

cmake -S "$src" -B "$build" -DANET_WERROR=ON -DANET_OSMESA=OFF || fail "configure failed"
cmake --build "$build" -j"$jobs" || fail "build failed"
t1=$(now)

# -- 2. nothing of OSMesa --------------------------------------------------
cache=$build/CMakeCache.txt
grep -q '^ANET_OSMESA:STRING=OFF$' "$cache" || fail "$cache: ANET_OSMESA is not OFF"
if grep -E '^[^/#]*OSMESA_' "$cache"; then
    fail "$cache: CMake looked for OSMesa although ANET_OSMESA=OFF (above)"
fi
if find "$build" -name '*.d' -exec grep -l 'GL/osmesa\.h' {} + | grep .; then
    fail "these objects include GL/osmesa.h (above)"
fi
if ldd "$build/anet" | grep -i osmesa; then
    fail "$build/anet loads OSMesa (above)"
fi
version=$("$build/anet" --version) || fail "anet --version failed"
printf '%s\n' "$version"
printf '%s\n' "$version" | grep -q '^GL backends (--gl) of this build: egl (the default)$' ||
    fail "anet --version does not list egl alone as the default"

# AUTO and ON where pkg-config has no osmesa.pc: every other .pc file of
# pkg-config's search path copied into a folder of its own (configure only)
pcdir=$build/no-osmesa-pc
rm -rf "$pcdir" "$build/auto" "$build/on"
mkdir -p "$pcdir"
for d in $(pkg-config --variable pc_path pkg-config | tr ':' ' '); do
    [ -d "$d" ] && for pc in "$d"/*.pc; do
        [ -e "$pc" ] && [ "$(basename "$pc")" != osmesa.pc ] && [ ! -e "$pcdir/$(basename "$pc")" ] &&
            cp "$pc" "$pcdir/"
    done
done
PKG_CONFIG_LIBDIR=$pcdir pkg-config --exists osmesa && fail "osmesa.pc is still found"
out=$(PKG_CONFIG_LIBDIR=$pcdir cmake -S "$src" -B "$build/auto" -DBUILD_TESTING=OFF 2>&1) ||
    { printf '%s\n' "$out"; fail "ANET_OSMESA=AUTO without osmesa.pc: configure failed"; }
printf '%s\n' "$out" | grep 'anet: GL backends' |
    grep -q 'egl only, the default (no OSMesa: OSMesa (pkg-config osmesa) was not found' ||
    { printf '%s\n' "$out"; fail "ANET_OSMESA=AUTO without osmesa.pc: not an EGL-only build"; }
echo "egl_only.sh: ANET_OSMESA=AUTO without osmesa.pc: an EGL-only build"
if out=$(PKG_CONFIG_LIBDIR=$pcdir cmake -S "$src" -B "$build/on" -DBUILD_TESTING=OFF \
    -DANET_OSMESA=ON 2>&1); then
    printf '%s\n' "$out"
    fail "ANET_OSMESA=ON without osmesa.pc: configure succeeded"
fi
printf '%s\n' "$out" | grep -q "anet: ANET_OSMESA=ON, but pkg-config finds no osmesa" ||
    { printf '%s\n' "$out"; fail "ANET_OSMESA=ON without osmesa.pc: not anet's error"; }
echo "egl_only.sh: ANET_OSMESA=ON without osmesa.pc: configure refused"
rm -rf "$pcdir" "$build/auto" "$build/on"
t2=$(now)

# -- 3. the whole suite ----------------------------------------------------
log=$build/egl_only.ctest.log
labelled=$(cd "$build" && ctest -N -L '^osmesa$' | sed -n 's/^ *Test *#[0-9]*: //p' | sort)
exclude='^$'
[ $all = 1 ] || exclude='^cli_fuzz_short$'
{
    (cd "$build" && ctest -j"$jobs" --output-on-failure -E "$exclude")
    echo $? > "$log.rc"
} 2>&1 | tee "$log"
rc=$(cat "$log.rc")
t3=$(now)

# (the log holds the sanitized suite's summary too, with the same names)
skipped=$(sed -n 's/^[[:space:]]*[0-9][0-9]* - \(.*\) (Skipped)$/\1/p' "$log" | sort -u)
echo "egl_only.sh: skipped, each with its reason:"
for t in $skipped; do
    why=$(awk -v t="$t" '$0 ~ "Testing: " t "$" {on = 1} on && /no OSMesa/ {print; exit}
                         on && / end time: / {exit}' \
        "$build/Testing/Temporary/LastTest.log")
    echo "  $t: ${why:-(no reason printed)}"
done
[ $all = 1 ] || echo "egl_only.sh: not run here: cli_fuzz_short (draws nothing: the first pass" \
    "ran the same code on the same inputs; --all runs it)"
[ "$skipped" = "$labelled" ] ||
    fail "skipped tests ($(echo $skipped)) are not the tests of OSMesa ($(echo $labelled))"
echo "egl_only.sh: configure and build $((t1 - t0)) s, checks $((t2 - t1)) s," \
    "the suite $((t3 - t2)) s; in all $((t3 - t0)) s"
[ "$rc" = 0 ] || fail "ctest failed (exit $rc): the failures are above, and in $log"
echo "egl_only.sh: the build without OSMesa passes"
