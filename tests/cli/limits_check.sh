#!/bin/sh
# limits_check.sh ANET WORKDIR: anet limits on the tiny sheet (12 x 12, two
# forces, two state times, 100 steps a probe): limits.csv has a row per
# force, time and method; at T = 0 euler, heun-full and rk4 are stable at
# 0.95 times their predicted limit c / lambda_max, are caught failing at
# 1.05 times it, and their measured limit lies within [0.95, 1.05] of it
# (issue 5's criterion); both charts are written as PNG (decoded back) and
# SVG, with the gnuplot script.
set -u
# the folder has a quote and a space: gnuplot runs there, with no shell
anet=$1; work="$2/it's a dir"
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "limits_check.sh: $*" >&2; exit 1; }
rm -rf "$work"
out=$("$anet" limits "$here/tiny.scene" -o "$work" --forces 0.5,0 --times 0,20 --steps 100) \
    || fail "anet limits failed: $out"
printf '%s\n' "$out"
csv=$work/limits.csv
[ -s "$csv" ] || fail "no limits.csv"
head -n 1 "$csv" | grep -q '^force,time,n_on,lambda_max,method,c,predicted,measured,ratio,at_095,at_105,' \
    || fail "limits.csv: unexpected header: $(head -n 1 "$csv")"
rows=$(($(wc -l < "$csv") - 1))
[ "$rows" = 16 ] || fail "limits.csv has $rows rows, expected 16 (2 forces x 2 times x 4 methods)"
for f in 0 0.5; do for t in 0 20; do for m in euler heun heun-full rk4; do
    n=$(awk -F, -v f="$f" -v t="$t" -v m="$m" \
        'NR > 1 && $1 == f && $2 == t && $5 == m && $7 > 0 && $8 > 0' "$csv" | wc -l)
    [ "$n" = 1 ] || fail "no single row with a predicted and a measured limit for f = $f, T = $t, $m"
done; done; done
awk -F, 'NR > 1 && $2 == 0 && ($5 == "euler" || $5 == "heun-full" || $5 == "rk4") {
        n++
        if (!($9 >= 0.95 && $9 <= 1.05)) { print "f = " $1 ", " $5 ": measured/predicted " $9 " outside [0.95, 1.05]"; bad = 1 }
        if ($10 != "stable") { print "f = " $1 ", " $5 ": fails at 0.95x (" $10 ")"; bad = 1 }
        if ($11 == "none") { print "f = " $1 ", " $5 ": not caught failing at 1.05x"; bad = 1 }
    }
    END { if (n != 6) { print "expected 6 rows at T = 0, found " n; bad = 1 }; exit bad }' "$csv" \
    || fail "issue 5's criterion not met at T = 0"
for f in limits.gp limits.svg limits_force.svg; do
    [ -s "$work/$f" ] || fail "no $f"
done
for f in limits.svg limits_force.svg; do
    grep -q '<svg' "$work/$f" && grep -q '</svg>' "$work/$f" || fail "$f is not a whole SVG"
done
for f in limits.png limits_force.png; do
    "$anet" compare "$work/$f" "$work/$f" > /dev/null || fail "$f is not a readable PNG"
done
# the charts' series (gnuplot's SVG of the same script): each method's
# measured limit against its prediction, the diagonal, the force chart's
# measured limits
python3 "$here/chart_check.py" "$work/limits.svg" 1 '^euler: c / ' '^heun: c / ' \
    '^heun-full: c / ' '^rk4: c / ' || fail "limits.svg lacks a method's points"
python3 "$here/chart_check.py" "$work/limits.svg" 2 '^measured = predicted$' \
    || fail "limits.svg lacks its diagonal"
python3 "$here/chart_check.py" "$work/limits_force.svg" 1 '^T = 20: measured$' \
    || fail "limits_force.svg lacks the measured limits"
# the CSV's own arithmetic, recomputed: predicted = c / lambda_max, ratio =
# measured / predicted (to its 5 printed digits)
awk -F, 'NR > 1 && $4 > 0 {
    p = $6 / $4; if ((($7 - p) / p) ^ 2 > 1e-12) { print "predicted " $0; exit 1 }
    r = $8 / $7; if ((r - $9) ^ 2 > 1e-8) { print "ratio " $0; exit 1 } }' "$csv" \
    || fail "limits.csv: a predicted limit or ratio does not follow from its row"
printf '%s\n' "$out" | grep -Eq '^ +0\.5 +0 +[0-9]+ +[0-9.]+ rk4 ' || fail "no table row for f = 0.5, T = 0, rk4"
echo "limits_check.sh: ok"
