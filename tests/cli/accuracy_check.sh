#!/bin/sh
# accuracy_check.sh ANET WORKDIR: anet accuracy on the tiny sheet with frozen
# states: the fitted orders are the methods' own (euler 1, the study's heun
# 1 with ON links rotating, heun-full 2, rk4 4, rkc 2, backward-euler 1),
# and it writes the CSV, both charts as PNG (decoded back) and SVG, and the
# gnuplot script.
set -u
# the folder has a quote and a space: gnuplot runs there, with no shell
anet=$1; work="$2/it's a dir"
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "accuracy_check.sh: $*" >&2; exit 1; }
rm -rf "$work"
out=$("$anet" accuracy "$here/tiny.scene" -o "$work" --time 1 --set activity.force=0.8 --frozen) \
    || fail "anet accuracy failed: $out"
printf '%s\n' "$out"
orders=$(printf '%s\n' "$out" | sed -n 's/^fitted orders (error against dt): //p')
order() { printf '%s\n' "$orders" | tr ',' '\n' | sed -n "s/^ *$1 \([0-9.]*\)$/\1/p"; }
check() { # method lo hi
    o=$(order "$1")
    [ -n "$o" ] || fail "no fitted order for $1"
    awk -v o="$o" -v lo="$2" -v hi="$3" 'BEGIN { exit !(o >= lo && o <= hi) }' \
        || fail "$1: order $o outside [$2, $3]"
}
check euler 0.8 1.2; check heun 0.8 1.3; check heun-full 1.8 2.5; check rk4 3.6 4.6
check rkc 1.8 2.5; check backward-euler 0.8 1.2
for f in accuracy.csv accuracy.gp work_precision.svg convergence.svg; do
    [ -s "$work/$f" ] || fail "no $f"
done
for f in work_precision.png convergence.png; do
    "$anet" compare "$work/$f" "$work/$f" > /dev/null || fail "$f is not a readable PNG"
done
# the charts draw every method's six points (gnuplot's SVG of the same script)
python3 "$here/chart_check.py" "$work/convergence.svg" 6 '^euler ' '^heun ' '^heun-full ' \
    '^rk4 ' '^rkc ' '^backward-euler ' || fail "convergence.svg lacks a method's points"
python3 "$here/chart_check.py" "$work/work_precision.svg" 6 '^euler$' '^heun$' '^heun-full$' \
    '^rk4$' '^rkc$' '^backward-euler$' '^adaptive$' || fail "work_precision.svg lacks a method's points"
# the orders fitted here from accuracy.csv (least squares of log error on
# log dt), not taken from anet's own fit
fit() {
    awk -F, -v m="$1" 'NR > 1 && $1 == m && $2 > 0 && $4 > 0 {
        x = log($2); y = log($4); n++; sx += x; sy += y; sxx += x * x; sxy += x * y }
        END { if (n < 3) exit 1; printf "%.3f", (n * sxy - sx * sy) / (n * sxx - sx * sx) }' \
        "$work/accuracy.csv"
}
refit() { # method lo hi
    o=$(fit "$1") || fail "accuracy.csv: fewer than 3 points for $1"
    echo "accuracy_check.sh: $1: order $o fitted from accuracy.csv"
    awk -v o="$o" -v lo="$2" -v hi="$3" 'BEGIN { exit !(o >= lo && o <= hi) }' \
        || fail "$1: order $o (from accuracy.csv) outside [$2, $3]"
}
refit euler 0.8 1.2; refit heun 0.8 1.3; refit heun-full 1.8 2.5; refit rk4 3.6 4.6
refit rkc 1.8 2.5; refit backward-euler 0.8 1.2
rows=$(($(wc -l < "$work/accuracy.csv") - 1))
[ "$rows" = 42 ] || fail "accuracy.csv has $rows rows, expected 42 (7 methods x 6)"
grep -q '^rk4,' "$work/accuracy.csv" || fail "no rk4 rows"
[ "$(head -n 1 "$work/accuracy.csv")" = "method,dt,tolerance,error,force_evals,cpu_s,wall_s" ] \
    || fail "unexpected header: $(head -n 1 "$work/accuracy.csv")"
awk -F, 'NR > 1 && !($7 > 0) { exit 1 }' "$work/accuracy.csv" || fail "a row without its wall time"
grep -q 'With switching' "$work/accuracy.gp" && fail "the frozen run's convergence chart explains switching"
# with switching (events): the convergence chart says why every order is near 1
out=$("$anet" accuracy "$here/tiny.scene" -o "$work/events" --time 1 --set activity.force=0.8) \
    || fail "anet accuracy (events) failed: $out"
grep -q "set label 1 \"With switching every fixed-step method is about first order" \
    "$work/events/accuracy.gp" || fail "the events run's convergence chart lacks its note"
echo "accuracy_check.sh: ok"
