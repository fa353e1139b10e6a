#!/bin/sh
# scene_picture.sh ANET DIR FILE W H ARGS...: runs `ANET run ARGS... -o DIR
# --quiet` (a ready scene in its quick version) and checks that the run
# wrote the picture DIR/FILE, a PNG of W x H pixels that reads back whole
# (`anet compare` of the file with itself counts its pixels).
anet=$1; dir=$2; file=$3; w=$4; h=$5; shift 5
rm -rf "$dir"
if ! "$anet" run "$@" -o "$dir" --quiet; then
    echo "scene_picture.sh: anet run $* failed" >&2
    exit 1
fi
if [ ! -f "$dir/$file" ]; then
    echo "scene_picture.sh: the run wrote no $file:" >&2
    ls "$dir" >&2
    exit 1
fi
out=$("$anet" compare "$dir/$file" "$dir/$file" 2>&1); code=$?
printf '%s\n' "$out"
if [ "$code" != 0 ] || ! printf '%s\n' "$out" | grep -q "differing pixels: 0 of $((w * h)) "; then
    echo "scene_picture.sh: $dir/$file is not a whole $w x $h PNG" >&2
    exit 1
fi
echo "scene_picture.sh: $file, $w x $h"
