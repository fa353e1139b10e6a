#!/bin/sh
# timing_line_check.sh ANET WORKDIR: the line anet run ends with says how
# much of the run the pictures took, when it draws any: with a movie and a
# snapshot, "(of which the pictures, drawn, encoded and written, P s; the
# rest, ... R us/step)" with P no more than the run's seconds and R the
# rest's share ((wall - P) / steps, to the printed digits); without
# pictures, no such part.
set -u
anet=$1; work=$2
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "timing_line_check.sh: $*" >&2; exit 1; }
rm -rf "$work"; mkdir -p "$work"
"$anet" run "$here/tiny.scene" -o "$work/pics" \
    --set 'outputs={ movie = { file = "m.mp4"; every = 0.5; width = 160; height = 120; }; snapshot = ({ file = "s.png"; }); }' \
    2> "$work/pics.err" || fail "the run with pictures failed: $(cat "$work/pics.err")"
line=$(grep '^anet: [0-9]* steps' "$work/pics.err") || fail "no closing line: $(cat "$work/pics.err")"
echo "$line"
echo "$line" | awk '{
    if (!match($0, /^anet: [0-9]+ steps \(t = [0-9.]+\) in [0-9.]+ s, [0-9.e+]+ us\/step \(of which the pictures, drawn, encoded and written, [0-9.]+ s; the rest, simulating and the other outputs, [0-9.e+]+ us\/step\); outputs in /)) exit 1
    n = $2; wall = $8; split($0, a, "written, "); p = a[2] + 0
    split($0, b, "other outputs, "); r = b[2] + 0
    if (p > wall + 0.005) exit 2
    want = 1e6 * (wall - p) / n
    if (want > 0 && (r < want * 0.5 - 1 || r > want * 1.5 + 1)) exit 3  # wall and P are rounded to 0.01 s
    exit 0 }' || fail "the closing line does not say what the pictures took, or its figures disagree (awk exit $?)"
"$anet" run "$here/tiny.scene" -o "$work/none" --set 'outputs={ summary = { file = "s.csv"; }; }' \
    2> "$work/none.err" || fail "the run without pictures failed"
grep -q '^anet: [0-9]* steps .* us/step; outputs in ' "$work/none.err" ||
    fail "without pictures: $(cat "$work/none.err")"
grep -q 'of which the pictures' "$work/none.err" && fail "a run without pictures speaks of them"
echo "timing_line_check.sh: all checks passed"
