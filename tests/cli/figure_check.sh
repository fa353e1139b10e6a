#!/bin/sh
# figure_check.sh ANET GROUP WORKDIR: the quick versions of a group of the
# study's figures (anet figure ID --quick), then figure_check.py checks
# their files, the shape of their CSVs and the physics that is cheap to
# assert, each against its own computation (docs/study.md, "Tests").
#   steady:   1, 3a, 3d, 5a     phi:      3b, 5b, 4a
#   loops:    3c, 6             pictures: 4b, 4c, 4d, 5c, 5d
#   samples:  7, 8              movies:   mov1, mov2
#   switching: 9
set -u
anet=$1; group=$2; work="$3/figure $group"
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "figure_check.sh: $*" >&2; exit 1; }
case $group in
    steady) figs="1 3a 3d 5a" ;;
    phi) figs="3b 5b 4a" ;;
    loops) figs="3c 6" ;;
    pictures) figs="4b 4c 4d 5c 5d" ;;
    samples) figs="7 8" ;;
    movies) figs="mov1 mov2" ;;
    switching) figs="9" ;;
    *) fail "no group $group" ;;
esac
rm -rf "$work"
mkdir -p "$work"
for f in $figs; do
    "$anet" figure "$f" --quick -o "$work/out" --jobs 2 > "$work/$f.claims" 2> "$work/$f.log" \
        || { cat "$work/$f.log" >&2; fail "anet figure $f --quick failed"; }
    for x in "$f.png" "$f.svg" "$f.csv" "$f.gp" "${f}_claims.csv"; do
        [ -s "$work/out/$x" ] || fail "figure $f: no $x"
    done
    # every claim it printed is in its claims file, and says it is quick
    n=$(($(wc -l < "$work/out/${f}_claims.csv") - 1))
    [ "$(grep -c '^quick ' "$work/$f.claims")" = "$n" ] \
        || fail "figure $f: $n claims in ${f}_claims.csv, not all printed as quick"
    grep -q "wrote $work/out/$f.png" "$work/$f.log" || fail "figure $f: no closing line"
done
# nothing half-written is left
leftover=$(find "$work/out" -name '*.tmp*' -o -name '.gnuplot.log' | head -1)
[ -z "$leftover" ] || fail "a temporary file is left: $leftover"
# started again, a figure runs nothing (every part done) and draws the same
for f in $figs; do cp "$work/out/$f.csv" "$work/$f.before"; done
f=${figs%% *}
"$anet" figure "$f" --quick -o "$work/out" --jobs 2 > /dev/null 2> "$work/again.log" \
    || fail "anet figure $f again failed"
grep -q 'runs; [0-9]* done before, 0 to run' "$work/again.log" &&
    ! grep -Eq 'done before, [1-9][0-9]* to run' "$work/again.log" \
    || fail "figure $f started again ran runs: $(cat "$work/again.log")"
cmp -s "$work/out/$f.csv" "$work/$f.before" || fail "figure $f drawn again differs"
/usr/bin/python3 "$here/figure_check.py" "$group" "$work/out" || fail "figure_check.py $group failed"
echo "figure_check.sh: $group ($figs) passed"
