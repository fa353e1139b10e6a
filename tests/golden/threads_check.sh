#!/bin/sh
# threads_check.sh ANET WORKDIR: the golden scene drawn with llvmpipe on 1, 2
# and 4 rasterizer threads (and in the calling thread) gives identical
# pixels: `anet compare` with no tolerance at all.
set -u
anet=$1; work=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
for t in 0 1 2 4; do
    LP_NUM_THREADS=$t "$anet" run "$here/golden.scene" -o "$work/t$t" --quiet || exit 1
done
for img in links.png text.png lattice.png network.png; do
    for t in 1 2 4; do
        "$anet" compare "$work/t0/$img" "$work/t$t/$img" --threshold 0 --no-aa \
            --max-diff-pixels 0 --max-diff-fraction 0 --min-psnr 1000 > "$work/cmp.log" 2>&1
        code=$?
        if [ "$code" != 0 ] || ! grep -q "max channel difference: 0/255" "$work/cmp.log"; then
            cat "$work/cmp.log"
            echo "threads_check.sh: $img differs between 0 and $t llvmpipe threads" >&2
            exit 1
        fi
    done
    echo "$img: identical on 0, 1, 2 and 4 threads"
done
