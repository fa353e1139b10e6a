#!/bin/sh
# threads_check.sh ANET WORKDIR: a run's files do not depend on its threads.
# A 64 x 64 sheet (4096 nodes) with switching, summary, observables, a
# trajectory and checkpoints, run on 1, 2 and 3 threads (--threads and the
# scene key), and once stopped on 3 threads and resumed on 2: every file
# the same, byte for byte. Then `anet bench --threads` finds the same bits,
# `anet info` reports the threads, auto gives 1 below the crossover, and
# bad values are refused naming the option or key.
set -eu
anet=$1
dir=$2
rm -rf "$dir"
mkdir -p "$dir"
cd "$dir"
fail() {
    echo "threads_check.sh: $*" >&2
    exit 1
}
sheet="--set network.rows=64 --set network.cols=64 --set activity.pattern=\"uniform\"
 --set activity.phi=0.3 --set activity.force=0.8 --set protocol=({time=30.0;average_from=20.0;})
 --set outputs={summary={file=\"summary.csv\";every=1.0;};observables={file=\"obs.csv\";every=0.5;};trajectory={file=\"traj.extxyz\";every=10.0;};checkpoint={every=5.0;};}"
# shellcheck disable=SC2086
"$anet" run -q -o t1 $sheet --threads 1
# shellcheck disable=SC2086
"$anet" run -q -o t2 $sheet --threads 2
# shellcheck disable=SC2086
"$anet" run -q -o t3 $sheet --set dynamics.threads=3
for f in summary.csv obs.csv traj.extxyz traj_bonds.csv; do
    [ -s "t1/$f" ] || fail "t1/$f missing"
    for t in t2 t3; do
        cmp -s "t1/$f" "$t/$f" || fail "$t/$f differs from the one-thread run's"
    done
done
# the resolved scene leaves the threads out: the runs are the same run
for t in t2 t3; do
    grep -v '^# command' "t1/resolved.scene" >a.txt
    grep -v '^# command' "$t/resolved.scene" >b.txt
    cmp -s a.txt b.txt || fail "$t/resolved.scene differs from t1's (threads must not be in it)"
done
grep -v '^# command' t1/resolved.scene | grep -q threads && fail "resolved.scene names the threads"
# stopped by a signal part way on 3 threads, resumed on 2
# shellcheck disable=SC2086
"$anet" run -o st $sheet --threads 3 >st.log 2>&1 &
pid=$!
i=0
while [ ! -d st/checkpoint ] && [ $i -lt 400 ]; do
    sleep 0.02
    i=$((i + 1))
done
# the first checkpoint is at t = 5 of 30: stop soon after it (an idle
# machine runs the whole 3000 steps in 0.4 s)
sleep 0.03
kill -INT $pid 2>/dev/null || true
wait $pid || true
grep -q 'interrupted at t = ' st.log || fail "the run on 3 threads was not stopped part way: $(tail -1 st.log)"
# shellcheck disable=SC2086
"$anet" run -q --resume st --threads 2 || fail "the resume on 2 threads failed"
for f in summary.csv obs.csv traj.extxyz; do
    cmp -s "t1/$f" "st/$f" || fail "st/$f (3 threads, stopped, resumed on 2) differs from t1's"
done
# the bench compares the bits itself
"$anet" bench --rows 48 --cols 40 --steps 200 --threads 3 >bench.txt
grep -q '^threads_same_bits: yes$' bench.txt || fail "bench: $(cat bench.txt)"
grep -q '^speedup_threads: [0-9.]*$' bench.txt || fail "bench prints no speed-up"
# info: what the scene gives
"$anet" info --set network.rows=50 --set network.cols=50 >i50.txt
grep -q '^threads: 1 (auto' i50.txt || fail "auto gave more than one thread to 2500 nodes"
"$anet" info --set network.rows=100 --set network.cols=100 --threads 2 >i100.txt
grep -q '^threads: 2 (dynamics.threads)$' i100.txt || fail "info: $(grep threads i100.txt)"
# memory linear in the nodes: from 40 x 40 to 80 x 80 to 160 x 160 the
# nodes grow by 4800 and then by 19200, so the heap's growth is 4 times
# larger the second time (within 5 %: what is not per node is fixed)
if grep -q '^memory: unknown (the C library counts no heap' i100.txt; then
    # a sanitized build: ASan's allocator serves malloc, mallinfo2 counts nothing
    echo "threads_check.sh: memory not checked in this build: $(grep '^memory:' i100.txt)"
    grep -q '^memory: unknown' bench.txt || fail "bench prints another memory than info"
else
    grep -q '^memory: .* MB ([0-9]* bytes a node' i100.txt || fail "info prints no memory per node"
    for n in 40 80 160; do
        "$anet" info --set network.rows=$n --set network.cols=$n >m$n.txt || fail "info at $n x $n"
        sed -n 's/^memory: .* (\([0-9]*\) bytes a node.*/\1/p' m$n.txt >b$n.txt
        [ -s b$n.txt ] || fail "info at $n x $n prints no memory: $(cat m$n.txt)"
    done
    awk -v a="$(cat b40.txt)" -v b="$(cat b80.txt)" -v c="$(cat b160.txt)" 'BEGIN {
        r = (c * 25600 - b * 6400) / (b * 6400 - a * 1600)
        printf "threads_check.sh: heap growth 80 -> 160 over 40 -> 80: %.3f (4 if linear)\n", r
        exit (r > 3.8 && r < 4.2) ? 0 : 1 }' || fail "memory is not linear in the nodes"
    grep -q '^memory: .* bytes a node' bench.txt || fail "bench prints no memory per node"
fi
grep -q '^speedup_threads_memory: [0-9][0-9.]* ' bench.txt || fail "bench prints no bandwidth ratio"
grep -q '^us_per_handover_3_threads: [0-9][0-9.]* ' bench.txt || fail "bench prints no hand-over time"
# bad values: the option, the key
if "$anet" run -q -o bad --threads 0 2>err.txt; then fail "--threads 0 accepted"; fi
grep -q -- '--threads: expected an integer in \[1, 256\] or auto' err.txt || fail "$(cat err.txt)"
if "$anet" run -q -o bad --set dynamics.threads=300 2>err.txt; then fail "threads 300 accepted"; fi
grep -q 'dynamics.threads' err.txt || fail "$(cat err.txt)"
echo "threads_check.sh: the same files on 1, 2 and 3 threads, and resumed across counts"
