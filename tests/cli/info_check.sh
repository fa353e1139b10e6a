#!/bin/sh
# info_check.sh ANET WORKDIR: the default scene's `anet info` figures that
# follow from theory, checked here rather than matched as any number:
# - lambda_max_springs: the unit-spring triangular lattice's stiffness
#   matrix peaks at 6 (at the zone's M point, 4 (1 + cos 60)), and a finite
#   free sheet's is a principal part of it less the missing bonds, so it is
#   at most 6 and near 6 on a 50 x 50 sheet (above 5.95);
# - dt_max_euler and dt_max_heun = 2 / lambda_max (both methods' real-axis
#   stability ends at -2), dt_max_rk4 = 2.785293563 / lambda_max (RK4's);
#   lambda_max itself at least the springs' (the active load adds to it);
# - phi = active_links / bonds.
set -u
anet=$1; work=$2
fail() { echo "info_check.sh: $*" >&2; exit 1; }
rm -rf "$work"; mkdir -p "$work"
"$anet" info > "$work/info.txt" || fail "anet info failed"
v() { sed -n "s/^$1: \([0-9.e+-]*\).*/\1/p" "$work/info.txt" | head -n 1; }
lam=$(v lambda_max); lams=$(v lambda_max_springs)
eu=$(v dt_max_euler); he=$(v dt_max_heun); r4=$(v dt_max_rk4)
phi=$(v phi); act=$(v active_links); bonds=$(v bonds)
for x in lam lams eu he r4 phi act bonds; do
    eval "[ -n \"\$$x\" ]" || fail "info prints no $x: $(cat "$work/info.txt")"
done
echo "info_check.sh: lambda_max $lam, springs $lams; dt_max euler $eu heun $he rk4 $r4; phi $phi = $act / $bonds"
awk -v l="$lam" -v s="$lams" 'BEGIN { exit !(s > 5.95 && s <= 6 && l >= s) }' \
    || fail "lambda_max_springs $lams not in (5.95, 6], or lambda_max $lam below it"
near() { awk -v a="$1" -v b="$2" 'BEGIN { d = (a - b) / b; exit !(d * d < 1e-10) }'; }
near "$eu" "$(awk -v l="$lam" 'BEGIN { print 2 / l }')" || fail "dt_max_euler $eu is not 2 / $lam"
near "$he" "$(awk -v l="$lam" 'BEGIN { print 2 / l }')" || fail "dt_max_heun $he is not 2 / $lam"
near "$r4" "$(awk -v l="$lam" 'BEGIN { print 2.785293563 / l }')" \
    || fail "dt_max_rk4 $r4 is not 2.7853 / $lam"
awk -v p="$phi" -v a="$act" -v b="$bonds" 'BEGIN { d = p - a / b; exit !(d * d < 1e-12) }' \
    || fail "phi $phi is not $act / $bonds"
echo "info_check.sh: ok"
