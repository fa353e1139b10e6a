#!/bin/sh
# figure_mpi_check.sh ANET MPIRUN WORKDIR: anet figure under `mpirun -n 2`
# gives the folder --jobs 1 gives, byte for byte: a figure of one part
# (Fig. 1) and one of two (Fig. 3c: MPI stays up from one part's sweep to
# the next); rank 0 alone prints and draws.
set -u
anet=$1; mpirun=$2; work=$3
fail() { echo "figure_mpi_check.sh: $*" >&2; exit 1; }
mpi() { "$mpirun" --allow-run-as-root --oversubscribe -n "$@"; }
rm -rf "$work"; mkdir -p "$work"
# both into the folder f (the runs' logs name it), the MPI one then moved
for f in 1 3c; do
    mpi 2 "$anet" figure $f --quick -o "$work/f" > "$work/mpi.$f.out" 2> "$work/mpi.$f.err" \
        || fail "mpirun -n 2 anet figure $f failed: $(cat "$work/mpi.$f.err")"
    [ "$(grep -c "wrote $work/f/$f.png" "$work/mpi.$f.err")" = 1 ] \
        || fail "figure $f: the closing line not once: $(cat "$work/mpi.$f.err")"
done
mv "$work/f" "$work/mpi"
for f in 1 3c; do
    "$anet" figure $f --quick -o "$work/f" --jobs 1 > "$work/one.$f.out" 2> "$work/one.$f.err" \
        || fail "anet figure $f --jobs 1 failed: $(cat "$work/one.$f.err")"
    cmp -s "$work/mpi.$f.out" "$work/one.$f.out" || fail "figure $f: the claims printed differ (not once?)"
done
diff -r "$work/mpi" "$work/f" > "$work/diff" || fail "mpirun -n 2 and --jobs 1 differ: $(head -n 5 "$work/diff")"
echo "figure_mpi_check.sh: mpirun -n 2 = --jobs 1, byte for byte"
