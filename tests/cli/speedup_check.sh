#!/bin/sh
# speedup_check.sh ANET WORKDIR: scripts/speedup_sweep.sh (the long, opt-in
# validation of docs/methods.md) on a 12 x 12 sheet for 20 time units per
# force, 2 seeds: every set-up's rows are written, the reference's difference
# from itself is 0 and agrees, the seeded set-ups carry a confidence
# interval, the chart is written as PNG (decoded back) and SVG; and bad
# options are refused.
set -u
anet=$1; work=$2
here=$(cd "$(dirname "$0")/../.." && pwd)
fail() { echo "speedup_check.sh: $*" >&2; exit 1; }
rm -rf "$work"
sh "$here/scripts/speedup_sweep.sh" -o "$work" -s 2 -x network.rows=12 -x network.cols=12 \
    -x 'protocol.[0].time=20.0' -x 'protocol.[0].average_from=10.0' "$anet" \
    || fail "speedup_sweep.sh failed"
csv=$work/speedup.csv
[ "$(head -n 1 "$csv")" = "case,title,force,seeds,rg_mean,rg_ci95,diff_from_ref,agrees,cpu_per_seed_s,speedup" ] \
    || fail "unexpected header: $(head -n 1 "$csv")"
for c in ref rkc02 rkc05 short meanfield relax; do
    n=$(awk -F, -v c="$c" '$1 == c' "$csv" | wc -l)
    [ "$n" -eq 5 ] || fail "$c: $n rows, expected 5 (one per force)"
done
awk -F, '$1 == "ref" && !($7 == 0 && $8 == "yes" && $4 == 2 && $6 > 0 && $10 == 1) { exit 1 }' "$csv" \
    || fail "the reference rows are not their own match"
awk -F, '$1 == "rkc02" && !($4 == 2 && $6 > 0) { exit 1 }' "$csv" || fail "rkc02 lacks seeds or CI"
awk -F, '$1 == "relax" && $4 != 1 { exit 1 }' "$csv" || fail "relax runs once"
[ -s "$work/speedup.svg" ] || fail "no speedup.svg"
"$anet" compare "$work/speedup.png" "$work/speedup.png" > /dev/null || fail "speedup.png is not a PNG"
# every set-up's five forces drawn (gnuplot's SVG of the same script)
python3 "$here/tests/cli/chart_check.py" "$work/speedup.svg" 5 '^heun dt 0\.01 \(the study\)' \
    '^rkc dt 0\.2 ' '^rkc dt 0\.5 ' 'for 2000 per force' '^mean-field ' '^relax ' \
    || fail "speedup.svg lacks a set-up's points"
sh "$here/scripts/speedup_sweep.sh" -s 0 "$anet" 2> "$work/err.txt" && fail "-s 0 accepted"
grep -q -- "-s needs a whole number" "$work/err.txt" || fail "no message for -s 0"
sh "$here/scripts/speedup_sweep.sh" -o "$work/x" /nonexistent/anet 2> "$work/err.txt" && fail "missing anet accepted"
grep -q "not an executable" "$work/err.txt" || fail "no message for a missing anet"
echo "speedup_check.sh: ok"
