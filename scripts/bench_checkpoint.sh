#!/bin/sh
# bench_checkpoint.sh [ANET]: what checkpoints cost (docs/benchmarks.md).
# The built-in scene (its 50 x 50 sheet, heun at dt = 0.01, its CSVs, its
# 1280 x 720 movie of a frame every 5, two PNGs and a heat map at the end)
# for 200 time units, run with checkpoints off, every 100 (the default) and
# every 2 (100 checkpoints, so 100 movie parts but only 41 frames: most
# parts hold none or one), three times each, interleaved; then with a
# frame every 0.5 (401 frames, 4 a part at every 2). Prints the median
# wall-clock seconds of each, the cost of one checkpoint (from the every-2
# runs against the off runs), and the size of one checkpoint.
set -eu
anet=${1:-./build/anet}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
now() { date +%s.%N; }
# run NAME EVERY [SETS...]: one run's seconds (EVERY off: no checkpoints)
run() {
    name=$1; every=$2; shift 2
    ck="outputs.checkpoint.every=$every"
    [ "$every" = off ] && ck="outputs.checkpoint.enabled=false"
    t0=$(now)
    "$anet" run -o "$work/$name" --quiet --set 'protocol=({ time = 200.0; average_from = 100.0; })' \
        --set "$ck" "$@" 2> /dev/null
    echo "$(now) - $t0" | bc
}
median() { printf '%s\n' "$@" | sort -g | sed -n 2p; }
for frames in 5 0.5; do
    off=""; def=""; many=""
    for k in 1 2 3; do
        off="$off $(run off off --set outputs.movie.every=$frames)"
        def="$def $(run def 100 --set outputs.movie.every=$frames)"
        many="$many $(run many 2 --set outputs.movie.every=$frames)"
    done
    o=$(median $off); d=$(median $def); m=$(median $many)
    printf 'a frame every %s: off %.2f s, every 100 %.2f s (%+.2f %%), every 2 %.2f s: %.1f ms a checkpoint\n' \
        "$frames" "$o" "$d" "$(echo "100 * ($d - $o) / $o" | bc -l)" "$m" "$(echo "1000 * ($m - $o) / 100" | bc -l)"
done
# the size of one: a run stopped by a signal keeps its checkpoint
"$anet" run -o "$work/size" --quiet --set 'protocol=({ time = 2000.0; })' 2> /dev/null &
pid=$!
sleep 3
kill -INT $pid
wait $pid || true
[ -f "$work/size/checkpoint/state.anet" ] &&
    echo "one checkpoint of the 50 x 50 sheet: $(wc -c < "$work/size/checkpoint/state.anet") bytes"
