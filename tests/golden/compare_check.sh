#!/bin/sh
# compare_check.sh ANET WORKDIR: `anet compare` on files it must refuse
# (exit 2): a truncated PNG, an empty file; --diff writes the diff image;
# --update-golden writes goldens that a --compare-to run then matches.
set -u
anet=$1; work=$2
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "compare_check.sh: $*" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work" || exit 1
head -c 3000 "$here/expected/links.png" > "$work/truncated.png"
: > "$work/empty.png"
for bad in truncated.png empty.png; do
    out=$("$anet" compare "$here/expected/links.png" "$work/$bad" 2>&1); code=$?
    echo "$bad: exit $code: $out"
    [ "$code" = 2 ] || fail "$bad: exit $code, expected 2"
    printf '%s' "$out" | grep -q "$bad" || fail "$bad: the message does not name the file"
done
# a difference, with its diff image
"$anet" compare "$here/expected/links.png" "$here/expected/tiny.png" --diff "$work/d.png" > "$work/out.txt"
code=$?
cat "$work/out.txt"
[ "$code" = 1 ] || fail "different images: exit $code, expected 1"
"$anet" compare "$work/d.png" "$work/d.png" > /dev/null || fail "the diff image is not a readable PNG"
# goldens written by --update-golden are then matched
"$anet" run "$here/tiny.scene" -o "$work/run1" --quiet --compare-to "$work/goldens" --update-golden \
    || fail "--update-golden failed"
[ -f "$work/goldens/tiny.png" ] || fail "--update-golden wrote no tiny.png"
"$anet" run "$here/tiny.scene" -o "$work/run2" --quiet --compare-to "$work/goldens" > "$work/run2.txt" \
    || { cat "$work/run2.txt"; fail "the updated goldens do not match a new run"; }
grep -q "tiny.png  *ok" "$work/run2.txt" || fail "no ok row for tiny.png"
echo "compare_check.sh: ok"
