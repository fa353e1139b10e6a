#!/bin/sh
# figure_check.sh ANET GROUP WORKDIR: the quick versions of a group of the
# study's figures (anet figure ID --quick), then figure_check.py checks
# their files, the shape of their CSVs and the physics that is cheap to
# assert, each against its own computation (docs/study.md, "Tests").
#   steady:   1, 3a, 3d, 5a     phi:      3b, 5b, 4a
#   loops:    6, 3c             pictures: 4b, 4c, 4d, 5c, 5d
#   samples:  7, 8              movies:   mov1, mov2
#   switching: 9
set -u
anet=$1; group=$2; work="$3/figure $group"
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "figure_check.sh: $*" >&2; exit 1; }
case $group in
    steady) figs="1 3a 3d 5a" ;;
    phi) figs="3b 5b 4a" ;;
    loops) figs="6 3c" ;;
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
# on one job (Fig. 6's nine loops run in turn instead of two at once), the
# same figure and the same runs, byte for byte
"$anet" figure "$f" --quick -o "$work/one" --jobs 1 > /dev/null 2> "$work/one.log" \
    || fail "anet figure $f --jobs 1 failed: $(cat "$work/one.log")"
for x in "$f.csv" "${f}_claims.csv" "$f.png"; do
    cmp -s "$work/out/$x" "$work/one/$x" || fail "figure $f: $x differs between --jobs 2 and --jobs 1"
done
for s in "$work/one/parts/"*/runs/*/summary.csv; do
    rel=${s#"$work/one/"}
    cmp -s "$s" "$work/out/$rel" || fail "$rel differs between --jobs 2 and --jobs 1"
done
/usr/bin/python3 "$here/figure_check.py" "$group" "$work/out" || fail "figure_check.py $group failed"
if [ "$group" = steady ]; then
    # the full-scale figure into the quick one's folder: refused, naming the
    # part's folder, nothing changed there
    before=$(cat "$work/out/parts/patterns/sweep.manifest")
    "$anet" figure 1 -o "$work/out" > /dev/null 2> "$work/mixed.err" && fail "a full figure 1 into the quick one's folder was not refused"
    grep -q "parts/patterns holds another sweep" "$work/mixed.err" || fail "the refusal: $(cat "$work/mixed.err")"
    [ "$(cat "$work/out/parts/patterns/sweep.manifest")" = "$before" ] || fail "the refused figure changed the part's manifest"
    # --scenes from a folder without the figure's scene: exit 2 naming it
    mkdir -p "$work/noscenes"
    "$anet" figure 1 --quick --scenes "$work/noscenes" -o "$work/ns" > /dev/null 2> "$work/ns.err"; rc=$?
    [ $rc = 2 ] && grep -q "noscenes/study/patterns.scene: missing: figure 1's part patterns reads this scene" "$work/ns.err" \
        || fail "--scenes without the scene: exit $rc: $(cat "$work/ns.err")"
    # --scenes from an edited copy: the change reaches the runs
    mkdir -p "$work/edited/study"
    sed 's/p_on = 1.0;/p_on = 0.5;/' "$here/../../scenes/study/patterns.scene" > "$work/edited/study/patterns.scene"
    "$anet" figure 1 --quick --scenes "$work/edited" -o "$work/ed" -q > /dev/null 2>&1 || fail "figure 1 from an edited scene failed"
    grep -q 'p_on = 0.5' "$work/ed/parts/patterns/runs/p0000-s000/resolved.scene" || fail "the edited scene did not reach the runs"
    grep -q ',2$' "$work/ed/1.csv" || fail "with p_on = 0.5 no active link is OFF in 1.csv"
fi
if [ "$group" = loops ]; then
    # Fig. 6 stopped by SIGINT while its loops run two at a time (longer
    # values: 150 time units each), started again: it goes on from the
    # runs' checkpoints, and its runs and picture are those of a run never
    # stopped
    long="--quick --set protocol.[*].time=150.0 --set protocol.[*].average_from=100.0"
    "$anet" figure 6 $long -o "$work/whole" --jobs 2 -q > /dev/null 2>&1 || fail "figure 6 (long) failed"
    "$anet" figure 6 $long -o "$work/stopped" --jobs 2 -q > /dev/null 2> "$work/stop.err" &
    pid=$!
    sleep 2
    kill -INT $pid
    wait $pid; rc=$?
    if [ $rc = 130 ]; then
        grep -q 'figure 6 stopped: run the same command again to go on' "$work/stop.err" ||
            grep -q 'sweep stopped' "$work/stop.err" || fail "the stop's message: $(cat "$work/stop.err")"
        "$anet" figure 6 $long -o "$work/stopped" --jobs 2 > /dev/null 2> "$work/again.err" ||
            fail "figure 6 started again failed: $(cat "$work/again.err")"
        grep -q 'from their checkpoints' "$work/again.err" || fail "nothing went on from a checkpoint"
        for s in "$work/whole/parts/"*/runs/*/summary.csv; do
            rel=${s#"$work/whole/"}
            cmp -s "$s" "$work/stopped/$rel" || fail "$rel: stopped and gone on differs from whole"
        done
        cmp -s "$work/whole/6.csv" "$work/stopped/6.csv" || fail "6.csv: stopped and gone on differs"
        echo "figure 6 stopped by SIGINT and started again: the whole run's files"
    else
        [ $rc = 0 ] || fail "figure 6 under SIGINT: exit $rc: $(cat "$work/stop.err")"
        echo "(figure 6 ended before the SIGINT: nothing to check)"
    fi
fi
echo "figure_check.sh: $group ($figs) passed"
