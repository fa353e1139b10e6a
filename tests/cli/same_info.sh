#!/bin/sh
# same_info.sh ANET SCENE [OUTDIR]: checks that `anet info SCENE` and `anet info`
# (the built-in default scene) both succeed and print identical lines apart
# from the `scene:` line, i.e. that SCENE builds the same network and runs
# the same protocol as the default. The `memory:` line is a measurement of
# the process's heap, not of the scene: the C library's own lazy
# allocations (made while a file is read, or later) move it by a few
# hundred bytes between the two (seen: 200 bytes in a build without
# OSMesa), so it is left out too.
set -u
anet=$1; scene=$2
dir=$(mktemp -d "${TMPDIR:-/tmp}/anet-same-info.XXXXXX") || exit 1
trap 'rm -rf "$dir"' EXIT
if ! "$anet" info "$scene" > "$dir/scene.txt" 2>&1; then
    cat "$dir/scene.txt"; echo "same_info.sh: anet info $scene failed" >&2; exit 1
fi
if ! "$anet" info > "$dir/default.txt" 2>&1; then
    cat "$dir/default.txt"; echo "same_info.sh: anet info (default scene) failed" >&2; exit 1
fi
grep -v -e '^scene:' -e '^memory:' "$dir/scene.txt" > "$dir/a.txt"
grep -v -e '^scene:' -e '^memory:' "$dir/default.txt" > "$dir/b.txt"
n=$(wc -l < "$dir/a.txt")
if [ "$n" -lt 20 ]; then
    cat "$dir/scene.txt"; echo "same_info.sh: only $n lines of figures" >&2; exit 1
fi
if ! diff "$dir/a.txt" "$dir/b.txt"; then
    echo "same_info.sh: $scene and the default scene differ (< scene, > default)" >&2; exit 1
fi
echo "same_info.sh: $scene matches the default scene ($n lines)"
