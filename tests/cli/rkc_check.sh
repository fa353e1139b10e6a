#!/bin/sh
# rkc_check.sh ANET WORKDIR: rkc at dt = 1, 6.7 times the explicit limit of
# the tiny sheet (anet info: dt_max_euler 0.149) and 320 times that of the
# sheet once folded (0.0031), with frozen switching states (so every method
# sees the same forces): the run ends, its final Rg is finite and below the
# flat sheet's (the core contracts it), and within 5 % of rk4 at dt = 0.001
# (below rk4's folded limit, 0.0043), the reference trajectory.
set -u
anet=$1; work=$2
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "rkc_check.sh: $*" >&2; exit 1; }
rm -rf "$work"
frozen='--set=activity.switching="frozen"'
"$anet" run "$here/tiny.scene" -o "$work/rkc" --quiet --set dynamics.dt=1.0 \
    '--set=dynamics.method="rkc"' "$frozen" || fail "rkc at dt = 1 failed"
"$anet" run "$here/tiny.scene" -o "$work/rk4" --quiet --set dynamics.dt=0.001 \
    '--set=dynamics.method="rk4"' "$frozen" || fail "rk4 at dt = 0.001 failed"
# the flat 12 x 12 sheet's Rg (rows of spacing sqrt(3)/2, every other row
# shifted by 1/2), computed here
rg0=$(awk 'BEGIN { for (j = 0; j < 12; j++) for (i = 0; i < 12; i++) {
                     x = i + 0.5 * (j % 2); y = j * sqrt(3) / 2; n++; sx += x; sy += y
                     sxx += x * x; syy += y * y }
                   printf "%.6f", sqrt((sxx + syy) / n - (sx / n) ^ 2 - (sy / n) ^ 2) }')
last() { tail -n 1 "$1" | cut -d, -f3; }
a=$(last "$work/rkc/observables.csv"); b=$(last "$work/rk4/observables.csv")
echo "rkc_check.sh: Rg at t = 35: rkc dt = 1 $a, rk4 dt = 0.001 $b, flat sheet $rg0"
awk -v a="$a" -v b="$b" -v r="$rg0" 'BEGIN {
    if (!(a == a + 0 && a > 0 && a < r)) exit 1
    d = (a - b) / b; if (d < 0) d = -d; exit !(d < 0.05) }' \
    || fail "rkc at dt = 1 ends at Rg $a: not finite, not contracted, or over 5 % from rk4's $b"
echo "rkc_check.sh: ok"
