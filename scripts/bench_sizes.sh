#!/bin/sh
# bench_sizes.sh ANET [THREADS] [SIZES]: the table of docs/benchmarks.md
# "Sizes": for each N x N sheet (default sizes 50 100 200 500 1000) the
# study's Heun step on 1 and THREADS (default 2) threads (`anet bench
# --threads`), its speed-up, ns a node-step, the memory a node, the memory
# bandwidth's own speed-up on those threads (the ceiling of a step that
# waits on memory) and the frames a second of the movie's 1280 x 720
# drawing as lod = "auto" draws that sheet (`anet bench --render`). Prints
# a Markdown table; the benches' own output goes to ${TMPDIR:-/tmp}.
# Stop other work on the machine first: both benches take the wall clock.
set -eu
anet=$1; threads=${2:-2}; sizes=${3:-"50 100 200 500 1000"}
dir=$(mktemp -d "${TMPDIR:-/tmp}/anet-bench-sizes.XXXXXX")
val() { sed -n "s/^$1: \([0-9.]*\).*/\1/p" "$2" | head -n 1; }
echo "| sheet | us a step, 1 thread | $threads threads | speed-up | ns a node-step, 1 thread | memory a node | bandwidth speed-up | frames a second (auto draws) |"
echo "|---|---|---|---|---|---|---|---|"
for n in $sizes; do
    steps=$((20000000 / (n * n)))
    [ "$steps" -ge 100 ] || steps=100
    "$anet" bench --rows "$n" --cols "$n" --threads "$threads" --steps "$steps" >"$dir/step_$n.txt"
    "$anet" bench --render --rows "$n" --cols "$n" --frames 3 >"$dir/render_$n.txt"
    s=$dir/step_$n.txt; r=$dir/render_$n.txt
    bytes=$(sed -n 's/^memory: .* (\([0-9]*\) bytes a node.*/\1/p' "$s")
    ways=$(sed -n 's/^auto_fps: .*draws \([a-z]*\) here.*/\1/p' "$r")
    printf '| %s x %s | %s | %s | %s | %s | %s B | %s | %s (%s) |\n' "$n" "$n" \
        "$(val us_per_step_1_thread "$s")" "$(val "us_per_step_${threads}_threads" "$s")" \
        "$(val speedup_threads "$s")" "$(val ns_per_node_step_1_thread "$s")" "$bytes" \
        "$(val speedup_threads_memory "$s")" "$(val auto_fps "$r")" "$ways"
done
echo "(the benches' output: $dir)"
