#!/bin/sh
# steady_check.sh ANET WORKDIR: anet accuracy --steady on the tiny sheet
# (T = 20, 3 seeds): steady.csv's header and its 17 rows, the reference's
# difference 0, finite positive intervals of the stochastic cases, the
# reference's mean and interval and one paired difference recomputed with
# awk from steady_runs.csv (t = 4.303 for 2 degrees of freedom), the chart
# as PNG (decoded back) and SVG; then --forces: agreement.csv and its chart.
set -u
# the folder has a quote and a space: gnuplot runs there, with no shell
anet=$1; work="$2/it's a dir"
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "steady_check.sh: $*" >&2; exit 1; }
rm -rf "$work"
out=$("$anet" accuracy "$here/tiny.scene" --steady --time 20 --seeds 3 -o "$work/steady") \
    || fail "anet accuracy --steady failed: $out"
printf '%s\n' "$out"
csv=$work/steady/steady.csv
runs=$work/steady/steady_runs.csv
[ "$(head -n 1 "$csv")" = \
  "case,method,dt,tolerance,seeds,rg_mean,rg_ci95,rg_diff,rg_diff_ci95,force_evals,cpu_s,status" ] \
    || fail "steady.csv header: $(head -n 1 "$csv")"
rows=$(($(wc -l < "$csv") - 1))
[ "$rows" = 17 ] || fail "steady.csv has $rows rows, expected 17 (15 stochastic, mean-field, quasi-static)"
[ "$(head -n 1 "$runs")" = \
  "force,case,method,dt,tolerance,seed,rg_avg,rg_avg_first_half,rg_avg_second_half,force_evals,cpu_s,status" ] \
    || fail "steady_runs.csv header: $(head -n 1 "$runs")"
# 15 stochastic cases x 3 seeds + 2 deterministic runs, all finishing here
runrows=$(($(wc -l < "$runs") - 1))
[ "$runrows" = 47 ] || fail "steady_runs.csv has $runrows rows, expected 47"
awk -F, 'NR > 1 && $1 == "reference" { n++
            if ($2 != "heun" || $3 != 0.01 || $5 != 3 || $8 != 0 || $9 != 0 || $12 != "ok") exit 1 }
         END { exit n != 1 }' "$csv" || fail "the reference row is not heun 0.01 with difference 0"
awk -F, 'NR > 1 && ($1 == "reference" || $1 == "stochastic") && $12 == "ok" { n++
            if (!($7 > 0 && $7 < 1)) { print "bad rg_ci95: " $0; exit 1 }
            if ($1 == "stochastic" && !($9 > 0 && $9 < 1)) { print "bad rg_diff_ci95: " $0; exit 1 } }
         NR > 1 && ($1 == "mean-field" || $1 == "quasi-static") {
            if ($12 != "ok" || $5 != 1 || !($9 > 0)) { print "bad: " $0; exit 1 } }
         END { if (n != 15) { print n " stochastic rows ok, expected 15"; exit 1 } }' "$csv" \
    || fail "intervals of steady.csv"
# the t interval by hand: mean, sd (n - 1), 4.303 sd / sqrt(3), of the
# reference's three time averages and of rkc 0.05's paired differences
check=$(awk -F, -v t=4.303 '
    FNR == NR { if (FNR > 1) {
                    if ($2 == "reference") { ref[$6] = $7 }
                    if ($3 == "rkc" && $4 == 0.05) { rkc[$6] = $7 } }
                next }
    function ci(v, n,   i, m, s) { m = 0; for (i = 1; i <= n; i++) m += v[i]; m /= n
                                   s = 0; for (i = 1; i <= n; i++) s += (v[i] - m) ^ 2
                                   M = m; H = t * sqrt(s / (n - 1)) / sqrt(n) }
    function near(a, b, tol) { return (a - b) ^ 2 <= tol ^ 2 }
    FNR > 1 && $1 == "reference" {
        ci(ref, 3)
        if (!near($6, M, 1e-9) || !near($7, H, 1e-5 * H)) { print "reference " M " " H " vs " $6 " " $7; bad = 1 } }
    FNR > 1 && $2 == "rkc" && $3 == 0.05 {
        for (i = 1; i <= 3; i++) d[i] = rkc[i] - ref[i]
        ci(d, 3)
        if (!near($8, M, 1e-9) || !near($9, H, 1e-4 * H)) { print "rkc 0.05 " M " " H " vs " $8 " " $9; bad = 1 }
        seen = 1 }
    END { if (!seen) print "no rkc 0.05 row"; exit bad || !seen }' "$runs" "$csv") \
    || fail "intervals recomputed from steady_runs.csv differ: $check"
for f in steady.gp steady_work_precision.svg; do
    [ -s "$work/steady/$f" ] || fail "no $f"
done
grep -q '<svg' "$work/steady/steady_work_precision.svg" || fail "steady_work_precision.svg is not SVG"
"$anet" compare "$work/steady/steady_work_precision.png" "$work/steady/steady_work_precision.png" \
    > /dev/null || fail "steady_work_precision.png is not a readable PNG"
# its series (gnuplot's SVG of the same script): the methods' cases and the reference
python3 "$here/chart_check.py" "$work/steady/steady_work_precision.svg" 2 '^heun$' '^rk4$' \
    '^rkc$' '^adaptive$' '^reference ' || fail "steady_work_precision.svg lacks a series"
printf '%s\n' "$out" | grep -q '^reference: heun dt = 0.01: Rg = ' || fail "no reference line"
printf '%s\n' "$out" | grep -q '^as accurate as the reference can tell' || fail "no summary line"

out=$("$anet" accuracy "$here/tiny.scene" --steady --time 10 --seeds 2 --forces 0.5,2 \
      -o "$work/agree") || fail "anet accuracy --steady --forces failed: $out"
printf '%s\n' "$out"
a=$work/agree/agreement.csv
[ "$(head -n 1 "$a")" = \
  "force,rg_stochastic,rg_stochastic_ci95,rg_mean_field,rg_quasi_static,mean_field_minus_stochastic,quasi_static_minus_stochastic,mean_field_agrees,quasi_static_agrees,force_evals_stochastic,force_evals_mean_field,force_evals_quasi_static,drift_stochastic,drift_stochastic_ci95,drift_mean_field" ] \
    || fail "agreement.csv header: $(head -n 1 "$a")"
awk -F, 'NR > 1 { n++; f[n] = $1
                  if (!($3 > 0) || ($8 != "yes" && $8 != "no") || ($9 != "yes" && $9 != "no")) exit 1 }
         END { exit !(n == 2 && f[1] == 0.5 && f[2] == 2) }' "$a" \
    || fail "agreement.csv rows: $(cat "$a")"
# agrees = the difference within the stochastic runs' 95% half-width,
# recomputed; and at f = 0.5 the mean field must agree: for small
# displacements the springs respond linearly, so the time-averaged shape
# is the shape under the mean force P f (the mean field) within the
# stochastic runs' interval
awk -F, 'NR > 1 { mf = ($6 ^ 2 <= $3 ^ 2) ? "yes" : "no"; qs = ($7 ^ 2 <= $3 ^ 2) ? "yes" : "no"
                  if ($8 != mf || $9 != qs) { print "agreement flags " $0; exit 1 }
                  if ($1 == 0.5 && $8 != "yes") { print "mean field off at f = 0.5: " $0; exit 1 } }' \
    "$a" || fail "agreement.csv: the verdicts"
grep -q '<svg' "$work/agree/agreement.svg" || fail "agreement.svg is not SVG"
python3 "$here/chart_check.py" "$work/agree/agreement.svg" 2 '^stochastic: ' '^quasi-static ' \
    || fail "agreement.svg lacks the forces' points"
# its legend above the plot, where it covers no data point or error bar
grep -q "^set key tmargin horizontal" "$work/agree/agreement.gp" || fail "agreement.gp: the key is not above the plot"
"$anet" compare "$work/agree/agreement.png" "$work/agree/agreement.png" > /dev/null \
    || fail "agreement.png is not a readable PNG"
echo "steady_check.sh: ok"
