#!/bin/sh
# valgrind.sh ANET VALGRIND WORKDIR: one `anet run` of tests/valgrind.scene
# (a 6 x 6 sheet for 2 time units: a 5-frame 160 x 120 movie, two snapshots
# and a network heat map, each its own GL context, all in one process)
# under valgrind's memcheck. It fails on any invalid read or write, any use
# of an uninitialised value, and any definitely, indirectly or possibly lost
# block, but for what Mesa loses itself (tests/valgrind.supp, each entry
# with its reason). Possibly lost counts too: a GL context anet never
# destroyed shows only so (memcheck finds only pointers into the middle of
# its blocks), and the clean run has none. The test `valgrind`; about 22 s
# (the run takes 0.3 s without memcheck).
#
# The build's default GL backend on llvmpipe: OSMesa, or EGL in a build
# without OSMesa (-DANET_OSMESA=OFF), whose driver Mesa unloads with the
# last context: --keep-debuginfo=yes keeps the names of its frames, so that
# what it loses is told from anet's. LP_NUM_THREADS=0 draws in the calling
# thread, which memcheck runs a fifth faster than llvmpipe's own threads (it
# runs one thread at a time anyway).
# For a report to act on, add --track-origins=yes (twice as slow).
set -u
anet=$1; valgrind=$2; work=$3
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "valgrind.sh: $*" >&2; exit 1; }
rm -rf "$work"; mkdir -p "$work"
log=$work/memcheck.log
export GALLIUM_DRIVER=llvmpipe LP_NUM_THREADS=0 LIBGL_ALWAYS_SOFTWARE=1
start=$(date +%s)
"$valgrind" --error-exitcode=1 --leak-check=full --show-leak-kinds=definite,indirect,possible \
    --errors-for-leak-kinds=definite,indirect,possible --suppressions="$here/valgrind.supp" \
    --num-callers=40 --keep-debuginfo=yes --log-file="$log" \
    "$anet" run "$here/valgrind.scene" -o "$work/out" --quiet
rc=$?
end=$(date +%s)
grep -E 'ERROR SUMMARY|definitely lost|indirectly lost|possibly lost|suppressed:' "$log"
echo "valgrind.sh: $((end - start)) s under memcheck, exit $rc"
if [ $rc != 0 ] || ! grep -q 'ERROR SUMMARY: 0 errors' "$log"; then
    head -n 400 "$log"
    fail "memcheck found errors (or anet failed, exit $rc): the report is above, and in $log"
fi
# the run did draw everything, in one process
[ "$(cat "$work/out/run.status")" = complete ] || fail "run.status: $(cat "$work/out/run.status")"
for f in movie.mp4 t1.png end.png stress_network.png; do
    [ -s "$work/out/$f" ] || fail "no $f written"
done
for f in t1.png end.png stress_network.png; do
    "$anet" compare "$work/out/$f" "$work/out/$f" > /dev/null || fail "$f is not a readable PNG"
done
echo "valgrind.sh: clean"
