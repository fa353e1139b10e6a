#!/bin/sh
# sweep_check.sh ANET WORKDIR: anet sweep on the tiny sheet (12 x 12, T = 35)
# over two forces x 3 samples:
# - every run's summary.csv equals a single `anet run` of the scene with the
#   same keys set (byte for byte), and sweep.csv holds those rows;
# - ensemble.csv's mean, sd and 95 % half-width of rg_mean recomputed with
#   awk from sweep.csv (t = 4.303 for 2 degrees of freedom);
# - --jobs 1 and --jobs 2 give the same files, byte for byte;
# - a sweep killed (SIGKILL) while it runs and started again gives the same
#   sweep.csv and ensemble.csv, and skips the runs it had done; one stopped
#   by SIGINT stops its runs with their checkpoints (exit 130) and, started
#   again, resumes them from there, with the same results;
# - the ensemble shape: O of each sample from a point's mean shape
#   recomputed with awk from the runs' state.csv;
# - bad input: an unknown key, an empty range, a seed key that is not a
#   seed, a folder holding another sweep: exit 2, a message naming the
#   fault, nothing written.
set -u
anet=$1; work="$2/sweep dir"
here=$(cd "$(dirname "$0")" && pwd)
scene=$here/tiny.scene
fail() { echo "sweep_check.sh: $*" >&2; exit 1; }
rm -rf "$work"
mkdir -p "$work"

"$anet" sweep "$scene" -o "$work/j2" --vary activity.force=1,2 --samples 3 --jobs 2 --quiet \
    || fail "the sweep failed"
[ -f "$work/j2/sweep.csv" ] && [ -f "$work/j2/ensemble.csv" ] || fail "no sweep.csv / ensemble.csv"
# 2 points x 3 samples x 4 force values (the scene's protocol) + the header
[ "$(wc -l < "$work/j2/sweep.csv")" = 25 ] || fail "sweep.csv has $(wc -l < "$work/j2/sweep.csv") lines, expected 25"
[ "$(wc -l < "$work/j2/ensemble.csv")" = 9 ] || fail "ensemble.csv has $(wc -l < "$work/j2/ensemble.csv") lines, expected 9"

# each run against the same run made alone (sample s: activity.seed = 1 + s)
for p in 0 1; do for s in 0 1 2; do
    f=$((p + 1)); seed=$((1 + s)); run=$(printf 'p%04d-s%03d' $p $s)
    "$anet" run "$scene" -o "$work/alone" --quiet --set activity.force=$f --set activity.seed=$seed \
        || fail "anet run of $run failed"
    cmp -s "$work/alone/summary.csv" "$work/j2/runs/$run/summary.csv" \
        || fail "$run: its summary.csv differs from anet run --set activity.force=$f --set activity.seed=$seed"
    cmp -s "$work/alone/state.csv" "$work/j2/runs/$run/state.csv" || fail "$run: state.csv differs"
    [ -f "$work/j2/runs/$run/done" ] || fail "$run: no done record"
    # sweep.csv's rows of the run are its summary's, after point,sample,force,seed
    tail -n +2 "$work/alone/summary.csv" | sed "s/^/$p,$s,$f,$seed,/" > "$work/want.csv"
    awk -F, -v p=$p -v s=$s 'NR > 1 && $1 == p && $2 == s' "$work/j2/sweep.csv" > "$work/got.csv"
    cmp -s "$work/want.csv" "$work/got.csv" || fail "sweep.csv's rows of $run are not its summary's"
    # the log's first line is the command that repeats the run
    head -n 1 "$work/j2/runs/$run/log" | grep -q "^# anet run .*--set 'activity.force=$f' --set 'activity.seed=$seed' -o" \
        || fail "$run: the log does not start with its anet run command: $(head -n 1 "$work/j2/runs/$run/log")"
done; done

# ensemble.csv against awk: rg_mean (column 9 of sweep.csv) over the samples
# of each point and force value (the force values of a point differ)
head -n 1 "$work/j2/ensemble.csv" | grep -q '^point,activity.force,stage,samples,force_mean,force_sd,force_ci95,' \
    || fail "ensemble.csv header: $(head -n 1 "$work/j2/ensemble.csv")"
col=$(head -n 1 "$work/j2/ensemble.csv" | tr , '\n' | grep -n '^rg_mean_mean$' | cut -d: -f1)
[ -n "$col" ] || fail "ensemble.csv has no rg_mean_mean"
awk -F, -v col="$col" '
    FNR == 1 { next }
    FILENAME ~ /sweep.csv$/ { k = $1 "," $6; n[k]++; x[k, n[k]] = $9; next }
    {   k = $1 "," $5; m = 0; for (i = 1; i <= n[k]; i++) m += x[k, i]; m /= n[k]
        s = 0; for (i = 1; i <= n[k]; i++) s += (x[k, i] - m)^2; sd = sqrt(s / (n[k] - 1))
        h = 4.303 * sd / sqrt(n[k])
        d1 = $col - m; d2 = $(col + 1) - sd; d3 = $(col + 2) - h
        if ($4 != 3 || d1 * d1 > 1e-20 || d2 * d2 > 1e-20 || (d3 / h)^2 > 1e-6) {
            printf "point %s stage row (force %s): mean %s sd %s ci %s, awk %g %g %g\n", $1, $5,
                   $col, $(col + 1), $(col + 2), m, sd, h; bad = 1 }
        rows++ }
    END { exit bad || rows != 8 }' "$work/j2/sweep.csv" "$work/j2/ensemble.csv" \
    || fail "ensemble.csv's rg_mean does not match the samples in sweep.csv"

# the chart of Rg against the force: its data are ensemble.csv's rg_mean
# mean and half-width at each point's last force value; the PNG decodes
for f in sweep_0.png sweep_0.svg sweep_0.gp sweep_0.csv; do
    [ -s "$work/j2/$f" ] || fail "no $f"
done
"$anet" compare "$work/j2/sweep_0.png" "$work/j2/sweep_0.png" > /dev/null || fail "sweep_0.png is not a readable PNG"
awk -F, -v col="$col" 'NR > 1 { last[$1] = $2 " " $col " " $(col + 2) } END { for (p = 0; p < 2; p++) print last[p] }' \
    "$work/j2/ensemble.csv" > "$work/want.txt"
grep -v '^#' "$work/j2/sweep_0.csv" | grep -v '^$' > "$work/got.txt"
cmp -s "$work/want.txt" "$work/got.txt" || fail "sweep_0.csv: $(cat "$work/got.txt"), ensemble.csv: $(cat "$work/want.txt")"

# --jobs 1 into the same folder name (each run's log and resolved.scene name
# it): the same files
mv "$work/j2" "$work/j2.kept"
"$anet" sweep "$scene" -o "$work/j2" --vary activity.force=1,2 --samples 3 --jobs 1 --quiet \
    || fail "the sweep with --jobs 1 failed"
diff -r "$work/j2" "$work/j2.kept" > "$work/jobs.diff" || fail "--jobs 1 and --jobs 2 differ: $(head -n 5 "$work/jobs.diff")"

# killed (SIGKILL) once its first run is done, then started again: the
# same results (runs 50 times longer, so that most are still to do)
long="protocol.[0].time=1000.0"
"$anet" sweep "$scene" -o "$work/whole" --set "$long" --vary activity.force=1,2 --samples 3 \
    --jobs 2 --quiet || fail "the longer sweep failed"
"$anet" sweep "$scene" -o "$work/k" --set "$long" --vary activity.force=1,2 --samples 3 \
    --jobs 2 --quiet 2> /dev/null &
pid=$!
i=0
while [ "$(ls "$work"/k/runs/*/done 2> /dev/null | wc -l)" -lt 1 ] && [ $i -lt 600 ]; do
    sleep 0.05; i=$((i + 1))
done
kill -9 $pid 2> /dev/null
wait $pid 2> /dev/null
before=$(ls "$work"/k/runs/*/done 2> /dev/null | wc -l)
[ "$before" -lt 6 ] || fail "the sweep ended before it could be killed"
out=$("$anet" sweep "$scene" -o "$work/k" --set "$long" --vary activity.force=1,2 --samples 3 \
    --jobs 2 2>&1) || fail "the resumed sweep failed: $out"
printf '%s\n' "$out" | grep -q "$before done before" || fail "the resumed sweep did not skip the $before done runs: $out"
cmp -s "$work/k/sweep.csv" "$work/whole/sweep.csv" || fail "the resumed sweep.csv differs"
cmp -s "$work/k/ensemble.csv" "$work/whole/ensemble.csv" || fail "the resumed ensemble.csv differs"
echo "killed after $before of 6 runs; resumed: the same sweep.csv and ensemble.csv"

# stopped by SIGINT (the sweep alone gets it) once a run has written a
# checkpoint: the runs going stop with their checkpoints, the sweep exits
# 130; started again it resumes them from there: the same results
"$anet" sweep "$scene" -o "$work/i" --set "$long" --vary activity.force=1,2 --samples 3 \
    --jobs 2 --quiet 2> "$work/i.err" &
pid=$!
i=0
while ! ls "$work"/i/runs/*/checkpoint/state.anet > /dev/null 2>&1 && [ $i -lt 600 ]; do
    sleep 0.05; i=$((i + 1))
done
kill -INT $pid
wait $pid; rc=$?
[ $rc = 130 ] || fail "the sweep stopped by SIGINT: exit $rc, expected 130: $(cat "$work/i.err")"
grep -q "run the same sweep again to go on" "$work/i.err" || fail "the stopped sweep's message: $(cat "$work/i.err")"
stopped=$(grep -l '^interrupted' "$work"/i/runs/*/run.status 2> /dev/null | wc -l)
[ "$stopped" -ge 1 ] || fail "no run stopped with its checkpoint: $(cat "$work"/i/runs/*/run.status)"
grep -l '^interrupted' "$work"/i/runs/*/run.status | while read -r r; do
    [ -f "$(dirname "$r")/checkpoint/state.anet" ] || fail "$(dirname "$r"): stopped without its checkpoint"
    if [ -f "$(dirname "$r")/failed" ]; then fail "$(dirname "$r"): a stopped run recorded as failed"; fi
done || exit 1
"$anet" sweep "$scene" -o "$work/i" --set "$long" --vary activity.force=1,2 --samples 3 \
    --jobs 2 --quiet || fail "the sweep started again after SIGINT failed"
resumed=$(grep -l '^# resumed from its checkpoint' "$work"/i/runs/*/log | wc -l)
[ "$resumed" = "$stopped" ] || fail "$stopped runs stopped, $resumed resumed from their checkpoints"
cmp -s "$work/i/sweep.csv" "$work/whole/sweep.csv" || fail "the sweep resumed after SIGINT: sweep.csv differs"
cmp -s "$work/i/ensemble.csv" "$work/whole/ensemble.csv" || fail "the sweep resumed after SIGINT: ensemble.csv differs"
echo "stopped by SIGINT: $stopped runs kept their checkpoints; resumed from them: the same sweep.csv and ensemble.csv"

# the costliest runs first: with one job, the run of 40 time units ends
# before the run of 1 that comes before it in the grid
"$anet" sweep "$scene" -o "$work/order" --quiet --set 'outputs.state.at=("end")' \
    --set 'protocol=({ time = 1.0; })' --vary 'protocol.[0].time=1.0,40.0' --jobs 1 \
    || fail "the sweep of two lengths failed"
[ "$work/order/runs/p0000-s000/done" -nt "$work/order/runs/p0001-s000/done" ] \
    || fail "the costlier run (p0001) did not run first"

# the same sweep described in the scene's own sweep group: the same tables
cp "$scene" "$work/grouped.scene"
cat >> "$work/grouped.scene" <<'END'
sweep = { vary = ( { key = "activity.force"; values = "1,2"; } ); samples = 3; };
END
"$anet" sweep "$work/grouped.scene" -o "$work/g" --quiet || fail "the scene's sweep group failed"
cmp -s "$work/g/sweep.csv" "$work/j2/sweep.csv" || fail "the scene's sweep group gives another sweep.csv"
cmp -s "$work/g/ensemble.csv" "$work/j2/ensemble.csv" || fail "the scene's sweep group gives another ensemble.csv"
"$anet" info "$work/grouped.scene" > "$work/info.txt" || fail "anet info of the grouped scene failed"
grep -q '^sweep: 2 points x 3 samples = 6 runs' "$work/info.txt" || fail "anet info: $(grep sweep "$work/info.txt")"
grep -q '^sweep_cpu_estimate: ' "$work/info.txt" || fail "anet info gives no sweep_cpu_estimate"
# --vary on the command line replaces the scene's
"$anet" sweep "$work/grouped.scene" -o "$work/g2" --quiet --vary activity.force=1 --samples 2 \
    || fail "--vary over the scene's sweep group failed"
[ "$(wc -l < "$work/g2/sweep.csv")" = 9 ] || fail "--vary and --samples do not replace the scene's"

# the ensemble shape: O of every sample of keep = 1 and keep = 0.97 from
# the mean shape of keep = 1 (--shape-from), recomputed with awk from the
# runs' last states
"$anet" sweep "$scene" -o "$work/shape" --quiet --vary network.keep=1.0,0.97 --samples 3 \
    --shape-from network.keep=1 || fail "the sweep with --shape-from failed"
[ -f "$work/shape/shapes/p0000.csv" ] && [ -f "$work/shape/shapes/p0001.csv" ] || fail "no mean shapes"
for p in 0 1; do
    "$anet" compare "$work/shape/shapes/p000$p.png" "$work/shape/shapes/p000$p.png" > /dev/null \
        || fail "shapes/p000$p.png (the mean shape and a sample) is not a readable PNG"
done
for f in "$work"/shape/runs/*/state.csv; do
    run=$(basename "$(dirname "$f")")
    awk -F, -v run="$run" 'NR > 1 { if ($1 > last) last = $1; t[NR] = $1; row[NR] = $2 "," $5 "," $6 }
        END { for (k in t) if (t[k] == last) print run "," row[k] }' "$f"
done > "$work/last.csv"
awk -F, -v want="$work/shape/shape.csv" '
    { split($1, pr, "-"); p = substr(pr[1], 2) + 0; x[$1, $2] = $3; y[$1, $2] = $4; n[$1]++
      if (p == 0) { mx[$2] += $3; my[$2] += $4; if ($2 == 0) m++ } }
    END {
        while ((getline line < want) > 0) {
            if (line ~ /^point/) continue
            split(line, f, ","); run = sprintf("p%04d-s%03d", f[1], f[2]); s = 0
            for (k = 0; k < n[run]; k++) { dx = x[run, k] - mx[k] / m; dy = y[run, k] - my[k] / m; s += dx * dx + dy * dy }
            o = sqrt(s / n[run]); d = o - f[6]
            if (d * d > 1e-18 || f[5] != 0) { print run ": O " f[6] ", awk " o; bad = 1 }
            rows++
        }
        exit bad || rows != 6 }' "$work/last.csv" || fail "shape.csv's O does not match the runs' states"
last_row=$(tail -n 1 "$work/shape/ensemble.csv")
[ -n "$(printf '%s' "$last_row" | awk -F, '{ print $(NF-2) }')" ] || fail "ensemble.csv: no o_mean on the last row"

# bad input: exit 2, the fault named, nothing written
bad() { # NAME REGEX ARGS...
    name=$1; regex=$2; shift 2
    out=$("$anet" sweep "$scene" -o "$work/bad-$name" "$@" 2>&1); rc=$?
    [ $rc = 2 ] || fail "$name: exit $rc, expected 2: $out"
    printf '%s\n' "$out" | grep -Eq -e "$regex" || fail "$name: message: $out"
    [ ! -e "$work/bad-$name" ] || fail "$name: wrote $work/bad-$name"
}
bad unknown_key "sweep point 0 \\(activity.forc=1\\): --set 'activity.forc=1': activity.forc: unknown key \\(did you mean 'activity.force'" \
    --vary activity.forc=1,2
bad empty_range "--vary 'activity.force=2:1:0.5': the range from 2 to 1 in steps of 0.5 is empty" \
    --vary activity.force=2:1:0.5
bad not_a_seed "--seed-key activity.force: not a seed key" --vary activity.force=1 --seed-key activity.force
bad empty_value "--vary 'activity.force=1,,2': an empty value" --vary activity.force=1,,2
bad no_values "--vary 'activity.force': expected KEY=VALUES" --vary activity.force
bad twice "--vary activity.force: given twice" --vary activity.force=1 --vary activity.force=2
bad shape_key "--shape-from 'network.keep=1': network.keep is not a varied key" \
    --vary activity.force=1 --shape-from network.keep=1
bad shape_value "--shape-from 'activity.force=3': activity.force has no value 3" \
    --vary activity.force=1,2 --shape-from activity.force=3
bad zip_lengths "--zip: --vary activity.phi has 3 values and --vary activity.force 2" \
    --vary activity.force=1,2 --vary activity.phi=0.1,0.2,0.3 --zip
out=$("$anet" sweep "$scene" -o "$work/j2" --vary activity.force=1,3 --samples 3 2>&1); rc=$?
[ $rc = 2 ] || fail "another sweep into a sweep's folder: exit $rc"
printf '%s\n' "$out" | grep -q "holds another sweep" || fail "another sweep's folder: $out"
diff -r "$work/j2" "$work/j2.kept" > /dev/null || fail "the refused sweep changed the folder"
mkdir -p "$work/other" && echo x > "$work/other/notes.txt"
out=$("$anet" sweep "$scene" -o "$work/other" --vary activity.force=1 2>&1); rc=$?
[ $rc = 2 ] && printf '%s\n' "$out" | grep -q "not empty and not a sweep's folder" \
    || fail "a folder of other files: exit $rc: $out"
[ "$(ls "$work/other")" = notes.txt ] || fail "the refused sweep wrote into a folder of other files"
echo "sweep_check.sh: all checks passed"
