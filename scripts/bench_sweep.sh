#!/bin/sh
# bench_sweep.sh [ANET]: the throughput of anet sweep (docs/benchmarks.md).
# Eight runs of the test sheet at 30 x 30 (T = 500, 50000 heun steps each) as
# one `anet run` after another, as a sweep with --jobs 1 and 2, and under
# mpirun with 1 and 2 ranks; then the cost a sweep adds to each run: eight
# runs of one step each, and the sweep's own part of 200 such runs. Prints
# wall-clock seconds and ratios.
set -eu
anet=${1:-./build/anet}
scene=$(cd "$(dirname "$0")/.." && pwd)/tests/cli/tiny.scene
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
now() { date +%s.%N; }
long="protocol=({ time = 500.0; })"
big="--set network.rows=30 --set network.cols=30"
t0=$(now)
for s in 1 2 3 4 5 6 7 8; do
    "$anet" run "$scene" -o "$work/alone" --quiet $big --set "$long" --set activity.seed=$s 2> /dev/null
done
alone=$(echo "$(now) - $t0" | bc)
t1=$(now); "$anet" sweep "$scene" -o "$work/j1" --quiet $big --set "$long" --samples 8 --jobs 1 2> /dev/null; j1=$(echo "$(now) - $t1" | bc)
t1=$(now); "$anet" sweep "$scene" -o "$work/j2" --quiet $big --set "$long" --samples 8 --jobs 2 2> /dev/null; j2=$(echo "$(now) - $t1" | bc)
mpi=""
if command -v mpirun > /dev/null; then
    m="mpirun --allow-run-as-root --oversubscribe -n"
    t1=$(now); $m 1 "$anet" sweep "$scene" -o "$work/r1" --quiet $big --set "$long" --samples 8 2> /dev/null; r1=$(echo "$(now) - $t1" | bc)
    t1=$(now); $m 2 "$anet" sweep "$scene" -o "$work/r2" --quiet $big --set "$long" --samples 8 2> /dev/null; r2=$(echo "$(now) - $t1" | bc)
    mpi=1
fi
short="protocol=({ time = 0.01; })"
end="outputs.state.at=(\"end\")"
t1=$(now); "$anet" sweep "$scene" -o "$work/short" --quiet --set "$short" --set "$end" --samples 8 --jobs 1 2> /dev/null; short_s=$(echo "$(now) - $t1" | bc)
t1=$(now)
for s in 1 2 3 4 5 6 7 8; do
    "$anet" run "$scene" -o "$work/alone1" --quiet --set "$short" --set "$end" --set activity.seed=$s 2> /dev/null
done
short_alone=$(echo "$(now) - $t1" | bc)
printf 'eight runs of 50000 steps (30 x 30), wall seconds:\n'
printf '  anet run one after another   %6.2f\n' "$alone"
printf '  anet sweep --jobs 1          %6.2f  (x%.2f)\n' "$j1" "$(echo "$alone / $j1" | bc -l)"
printf '  anet sweep --jobs 2          %6.2f  (x%.2f; x%.2f over --jobs 1)\n' "$j2" \
    "$(echo "$alone / $j2" | bc -l)" "$(echo "$j1 / $j2" | bc -l)"
if [ -n "$mpi" ]; then
    printf '  mpirun -n 1 anet sweep       %6.2f  (x%.2f)\n' "$r1" "$(echo "$alone / $r1" | bc -l)"
    printf '  mpirun -n 2 anet sweep       %6.2f  (x%.2f; x%.2f over -n 1)\n' "$r2" \
        "$(echo "$alone / $r2" | bc -l)" "$(echo "$r1 / $r2" | bc -l)"
fi
printf 'eight runs of one step: per run %.1f ms in a sweep (--jobs 1), %.1f ms as anet run\n' \
    "$(echo "1000 * $short_s / 8" | bc -l)" "$(echo "1000 * $short_alone / 8" | bc -l)"
# the scheduler's own part: 200 runs of one step, no state output (so no
# ensemble shape), as the sweep reports it (its time minus the runs')
grep -v 'state ' "$scene" > "$work/nostate.scene"
"$anet" sweep "$work/nostate.scene" -o "$work/own" --set "$short" --samples 200 --jobs 1 2>&1 |
    sed -n 's/.*the sweep.s own part: /the sweep'"'"'s own part, 200 runs of one step: /p'
