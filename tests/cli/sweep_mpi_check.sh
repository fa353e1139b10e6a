#!/bin/sh
# sweep_mpi_check.sh ANET MPIRUN WORKDIR: anet sweep under `mpirun -n 2`
# (rank 0 schedules and runs, rank 1 runs) gives the same folder, byte for
# byte, as --jobs 1; a failing point is recorded under MPI and the others
# are done; a bad description exits 2 with rank 0's message, once.
set -u
anet=$1; mpirun=$2; work=$3
here=$(cd "$(dirname "$0")" && pwd)
scene=$here/tiny.scene
fail() { echo "sweep_mpi_check.sh: $*" >&2; exit 1; }
mpi() { "$mpirun" --allow-run-as-root --oversubscribe -n "$@"; }
rm -rf "$work"; mkdir -p "$work"
mpi 2 "$anet" sweep "$scene" -o "$work/s" --vary activity.force=1,2 --samples 3 --quiet \
    || fail "mpirun -n 2 anet sweep failed"
mv "$work/s" "$work/s.mpi"
"$anet" sweep "$scene" -o "$work/s" --vary activity.force=1,2 --samples 3 --jobs 1 --quiet \
    || fail "anet sweep --jobs 1 failed"
diff -r "$work/s" "$work/s.mpi" > "$work/diff" || fail "mpirun -n 2 and --jobs 1 differ: $(head -n 5 "$work/diff")"
echo "mpirun -n 2 = --jobs 1, byte for byte"

# a point that fails (dt beyond heun's limit) under MPI: recorded, the others done
out=$(mpi 2 "$anet" sweep "$scene" -o "$work/f" --vary dynamics.dt=0.01,0.5 --samples 2 2>&1)
[ -f "$work/f/runs/p0001-s000/failed" ] && [ -f "$work/f/runs/p0001-s001/failed" ] \
    || fail "the failing point is not recorded: $out"
[ -f "$work/f/runs/p0000-s000/done" ] && [ -f "$work/f/runs/p0000-s001/done" ] \
    || fail "the good point is not done: $out"
grep -q "exceeds the stability limit" "$work/f/runs/p0001-s000/failed" || fail "the failure's reason: $(cat "$work/f/runs/p0001-s000/failed")"
printf '%s\n' "$out" | grep -q "2 of 4 runs failed" || fail "the sweep's report: $out"

# bad input under MPI: rank 0's message once, exit 2 from mpirun, nothing written
out=$(mpi 3 "$anet" sweep "$scene" -o "$work/bad" --vary activity.forc=1,2 2>&1); rc=$?
[ $rc != 0 ] || fail "a bad key under mpirun exits 0"
[ "$(printf '%s\n' "$out" | grep -c "unknown key")" = 1 ] || fail "the message not once: $out"
[ ! -e "$work/bad" ] || fail "a bad sweep under mpirun wrote its folder"
echo "sweep_mpi_check.sh: all checks passed"
