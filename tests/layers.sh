#!/bin/sh
# layers.sh SRC: every #include "LAYER/..." in SRC/<layer>/ names a layer it
# may include (docs/architecture.md, "Layers"): data flows one way, so a
# lower layer never includes a higher one. Prints each violation as
# FILE:LINE and exits 1 if there is one.
set -u
src=$1
# layer: the layers its files may include (itself included)
allowed() {
    case $1 in
    core) echo "core" ;;
    scene) echo "core scene" ;;
    sim) echo "core scene sim" ;;
    io) echo "core io" ;;
    render) echo "core render" ;;
    compare) echo "core io compare" ;;
    run) echo "core scene sim io render run" ;;
    study) echo "core scene sim io render run study" ;;
    cli) echo "core scene sim io render compare run study cli" ;;
    *) echo "" ;;
    esac
}
out=$(for dir in "$src"/*/; do
    layer=$(basename "$dir")
    ok=$(allowed "$layer")
    if [ -z "$ok" ]; then
        echo "$dir: a folder that is not a known layer (add it to tests/layers.sh and docs/architecture.md)"
        continue
    fi
    for f in "$dir"*.c "$dir"*.h; do
        [ -e "$f" ] || continue
        grep -n '^[[:space:]]*#[[:space:]]*include[[:space:]]*"[a-z_]*/' "$f" |
        while IFS= read -r line; do
            n=${line%%:*}
            inc=$(printf '%s\n' "$line" | sed 's/.*include[[:space:]]*"\([a-z_]*\)\/.*/\1/')
            case " $ok " in
            *" $inc "*) ;;
            *) echo "$f:$n: the $layer layer includes $inc/ (it may include: $ok)" ;;
            esac
        done
    done
done)
if [ -n "$out" ]; then
    printf '%s\n' "$out"
    exit 1
fi
echo "layers.sh: every include of $src stays in its layer or goes down"
