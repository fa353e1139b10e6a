#!/bin/sh
# interrupt_check.sh ANET FFPROBE WORKDIR: anet run stopped by a signal.
# The tiny sheet with a small movie runs for long; once it has written some
# rows it gets SIGINT (then, in a second run, SIGTERM):
# - the exit code is 128 + the signal, with a message naming the time;
# - every CSV ends on a whole row, and summary.csv's last row is marked partial;
# - the movie was renamed into place and plays (ffprobe counts its frames);
# - no temporary file is left, and run.status says "interrupted: ...".
# Then two signals at once end the run at once; a temporary may be left,
# and the next run into the folder removes it. (Resuming: resume_check.sh.)
set -u
anet=$1; ffprobe=$2; work=$3
here=$(cd "$(dirname "$0")" && pwd)
scene=$here/tiny.scene
fail() { echo "interrupt_check.sh: $*" >&2; exit 1; }
rm -rf "$work"; mkdir -p "$work"
movie="outputs.movie={ file = \"m.mp4\"; every = 0.5; width = 64; height = 64; }"
long="protocol=({ time = 100000.0; })"
# run DIR SIGNAL: starts the run, signals it after 5 observables rows, waits
run() {
    "$anet" run "$scene" -o "$1" --quiet --set "$long" --set "$movie" \
        --set 'outputs.state.at=("end")' 2> "$1.err" &
    pid=$!
    i=0
    while [ "$(cat "$1/observables.csv" 2> /dev/null | wc -l)" -lt 6 ] && [ $i -lt 400 ]; do
        sleep 0.05; i=$((i + 1))
    done
    kill -"$2" $pid
    wait $pid
}
for sig in INT:2 TERM:15; do
    num=${sig#*:}; sig=${sig%:*}
    d="$work/$sig"
    run "$d" $sig; rc=$?
    want=$((128 + num))
    [ $rc = $want ] || fail "SIG$sig: exit $rc, expected $want: $(cat "$d.err")"
    grep -q "interrupted at t = .* by signal" "$d.err" || fail "SIG$sig: the message: $(cat "$d.err")"
    for f in observables.csv summary.csv; do
        [ "$(tail -c 1 "$d/$f" | od -An -c | tr -d ' ')" = '\n' ] || fail "SIG$sig: $f does not end on a whole row"
    done
    tail -n 1 "$d/summary.csv" | grep -q ',1$' || fail "SIG$sig: summary.csv's last row is not marked partial: $(tail -n 1 "$d/summary.csv")"
    frames=$("$ffprobe" -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames \
        -of csv=p=0 "$d/m.mp4") || fail "SIG$sig: the movie does not play"
    [ "$frames" -ge 1 ] || fail "SIG$sig: the movie has $frames frames"
    ls "$d" | grep -q 'tmp-' && fail "SIG$sig: temporaries left: $(ls "$d")"
    grep -q '^interrupted: interrupted at t = ' "$d/run.status" || fail "SIG$sig: run.status: $(cat "$d/run.status")"
    echo "SIG$sig: exit $rc, whole CSVs, a partial summary row, a movie of $frames frames"
done

# two signals: the second ends the run at once; resuming cleans up.
# The run is stopped (SIGSTOP) while both are sent, so that both are
# pending when it continues. Its threads may take them in either order, so
# it dies of one or the other (130 or 143); that it died at once, not by
# the graceful stop, shows in the movie part's temporary left behind
d="$work/twice"
"$anet" run "$scene" -o "$d" --quiet --set "$long" --set "$movie" 2> /dev/null &
pid=$!
i=0
# once a movie part's temporary exists (its first frame is being encoded)
while ! ls "$d/checkpoint" 2> /dev/null | grep -q '^movie-0000.mp4.tmp-' && [ $i -lt 400 ]; do sleep 0.05; i=$((i + 1)); done
kill -STOP $pid; kill -INT $pid; kill -TERM $pid; kill -CONT $pid
wait $pid; rc=$?
[ $rc = 130 ] || [ $rc = 143 ] || fail "two signals: exit $rc, expected 130 or 143 (killed by the second)"
ls "$d/checkpoint" | grep -q '^movie-.*tmp-' || fail "two signals: no temporary left to clean up, so the test tests nothing: $(ls "$d" "$d/checkpoint")"
[ "$(head -n 1 "$d/run.status")" = running ] || fail "a run killed outright: run.status says $(cat "$d/run.status")"
# killed before its first checkpoint, it has nothing to go on from:
# --resume runs it from the start (shortened), saying so, and the stale
# temporaries go
"$anet" run "$scene" --resume "$d" --set 'protocol=({ time = 1.0; })' \
    --set 'outputs.state.at=("end")' 2> "$d.err" || fail "the run resumed after a double signal failed: $(cat "$d.err")"
grep -q "had no checkpoint yet: ran from the start" "$d.err" || fail "--resume without a checkpoint: $(cat "$d.err")"
[ -e "$d/checkpoint" ] && fail "a completed run left its checkpoint folder: $(ls "$d/checkpoint")"
ls "$d" | grep -q 'tmp-' && fail "a later run left the stale temporaries: $(ls "$d")"
[ "$(cat "$d/run.status")" = complete ] || fail "the later run: run.status says $(cat "$d/run.status")"

# a run into a folder another anet is writing is refused
d="$work/busy"
"$anet" run "$scene" -o "$d" --quiet --set "$long" 2> /dev/null &
pid=$!
i=0
while ! grep -q "^pid $pid" "$d/run.status" 2> /dev/null && [ $i -lt 400 ]; do sleep 0.05; i=$((i + 1)); done
"$anet" run "$scene" -o "$d" --quiet --restart 2> "$d.err"; rc=$?
kill -INT $pid; wait $pid
[ $rc = 2 ] && grep -q "another anet (pid $pid) is running there" "$d.err" ||
    fail "a second run into a busy folder: exit $rc: $(cat "$d.err")"
echo "a run into a folder another anet writes: refused"
echo "interrupt_check.sh: all checks passed"
