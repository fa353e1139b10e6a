#!/bin/sh
# resume_check.sh ANET FFMPEG WORKDIR: movie runs stopped at random moments
# (SIGINT and kill -9) and resumed give the uninterrupted run's outputs.
#
# A 30 x 30 sheet through a long stage (300 time units) and a force sweep, with a movie,
# every CSV output (every switch of every link too) and checkpoints every 10 time units, runs once straight.
# Then runs of the same scene are stopped at random moments (a fraction
# 0.15 to 0.9 of the straight run's wall time; the seed is printed, and
# ANET_RESUME_SEED=S repeats it), one of them twice, and each time:
# - what is left is valid: every CSV ends on a whole row; run.status says
#   interrupted (SIGINT) or running (kill -9); after SIGINT the movie plays;
# - a new run into the folder is refused, naming --resume; (after kill -9)
#   so is --resume with a movie part the checkpoint counts missing;
# And a run that meets a file size limit keeps its checkpoint, and goes on
# once there is room.
# - `anet run --resume DIR` completes, every CSV byte for byte the straight
#   run's, and the movie has exactly the straight run's frames: after kill
#   -9 (resumed from a scheduled checkpoint) the same decoded frames; after
#   SIGINT (which ends a movie part early, so the frames up to the next
#   checkpoint are encoded from a key frame) all others the same and those
#   within 30 dB PSNR of the straight run's.
set -u
anet=$1; ffmpeg=$2; work=$3
ffprobe=$(dirname "$ffmpeg")/ffprobe
here=$(cd "$(dirname "$0")" && pwd)
scene=$here/tiny.scene
fail() { echo "resume_check.sh: $*" >&2; exit 1; }
rm -rf "$work"; mkdir -p "$work"
seed=${ANET_RESUME_SEED:-$(date +%s)}
echo "resume_check.sh: seed $seed (ANET_RESUME_SEED=$seed repeats these moments)"

# run DIR [EXTRA...]: the scene into DIR, as this process (exec: so that
# `run ... &` gives anet's pid, and the caller runs it in a subshell)
run() {
    d=$1; shift
    exec "$anet" run "$scene" -o "$d" --quiet \
        --set 'network={ rows = 30; cols = 30; jitter = 0.01; }' \
        --set 'protocol=({ time = 300.0; average_from = 10.0; }, { force = { from = 0.0; to = 0.4; step = 0.2; }; time = 5.0; average_from = 2.0; })' \
        --set 'outputs.movie={ file = "m.mp4"; every = 0.5; width = 64; height = 64; }' \
        --set 'outputs.state.at=(1.0, 50.0, "end")' \
        --set 'outputs.switches={ file = "switches.csv"; links = 0; }' \
        --set 'outputs.checkpoint.every=10.0' "$@"
}
frames() { "$ffprobe" -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$1"; }
now_ms() { date +%s%3N; }

t0=$(now_ms)
(run "$work/straight") 2> "$work/straight.err" || fail "the straight run: $(cat "$work/straight.err")"
wall=$(( $(now_ms) - t0 ))
nframes=$(frames "$work/straight/m.mp4") || fail "the straight run's movie does not play"
"$ffmpeg" -v error -i "$work/straight/m.mp4" -f framemd5 - | grep -v '^#' > "$work/straight.md5"
echo "straight run: $wall ms, $nframes frames"

k=0
# pause SEED-INDEX: a random moment of the straight run's wall time, in seconds
moment() {
    awk -v s="$seed" -v k="$1" -v w="$wall" 'BEGIN { srand(s + 7919 * k); printf "%.3f", w / 1000 * (0.15 + 0.75 * rand()) }'
}
# stop DIR SIGNAL [--resume]: starts (or resumes) the run and sends SIGNAL at a random moment
stop() {
    d=$1; sig=$2; shift 2
    k=$((k + 1))
    if [ "${1:-}" = --resume ]; then
        "$anet" run --resume "$d" --quiet 2> "$d.err" &
    else
        (run "$d") 2> "$d.err" &
    fi
    pid=$!
    sleep "$(moment $k)"
    kill -"$sig" $pid 2> /dev/null
    wait $pid
    rc=$?
    if [ $rc = 0 ]; then
        echo "  ($sig came after the run had ended: nothing to check)"
        return 1
    fi
    want=130; [ "$sig" = KILL ] && want=137
    [ $rc = $want ] || fail "$d: SIG$sig: exit $rc, expected $want: $(cat "$d.err")"
    for f in observables.csv summary.csv state.csv state_links.csv switches.csv; do
        [ ! -s "$d/$f" ] || [ "$(tail -c 1 "$d/$f" | od -An -c | tr -d ' ')" = '\n' ] ||
            fail "$d: SIG$sig: $f does not end on a whole row"
    done
    case $sig in
    INT)
        head -n 1 "$d/run.status" | grep -q '^interrupted: ' || fail "$d: run.status: $(cat "$d/run.status")"
        grep -q "go on with: anet run --resume $d" "$d.err" || fail "$d: the message: $(cat "$d.err")"
        n=$(frames "$d/m.mp4") || fail "$d: after SIGINT the movie does not play"
        echo "  SIGINT at $(sed -n 's/^interrupted: interrupted at \(t = [0-9.e+]*\).*/\1/p' "$d/run.status"): exit 130, whole CSVs, a movie of $n frames"
        ;;
    KILL)
        if [ "$(head -n 1 "$d/run.status")" = complete ]; then
            # killed between writing its last output and its exit: it had ended
            echo "  (KILL came as the run was exiting, its outputs complete: nothing to check)"
            return 1
        fi
        [ "$(head -n 1 "$d/run.status")" = running ] || fail "$d: after kill -9 run.status says $(cat "$d/run.status")"
        echo "  kill -9: whole CSVs, run.status running"
        ;;
    esac
    [ -f "$d/checkpoint/state.anet" ] || { echo "  (stopped before the first checkpoint)"; return 0; }
    (run "$d") 2> "$d.refused" && fail "$d: a new run into a stopped run's folder was not refused"
    grep -q "resume it with .anet run --resume $d" "$d.refused" || fail "$d: the refusal: $(cat "$d.refused")"
    return 0
}

# resume DIR KIND: resumes DIR to the end and compares it with the straight
# run; KIND kill: the same decoded frames; int: within 30 dB of them
resume() {
    d=$1
    # (a resumed run the signal came too late for has completed already)
    [ "$(cat "$d/run.status")" = complete ] ||
        "$anet" run --resume "$d" --quiet 2> "$d.err" || fail "$d: --resume: $(cat "$d.err")"
    for f in observables.csv summary.csv state.csv state_links.csv switches.csv; do
        cmp -s "$work/straight/$f" "$d/$f" || fail "$d: $f differs from the straight run's"
    done
    [ "$(cat "$d/run.status")" = complete ] || fail "$d: run.status says $(cat "$d/run.status")"
    [ -e "$d/checkpoint" ] && fail "$d: a completed run left its checkpoint: $(ls "$d/checkpoint")"
    ls "$d" | grep -q 'tmp-' && fail "$d: temporaries left: $(ls "$d")"
    n=$(frames "$d/m.mp4") || fail "$d: the resumed movie does not play"
    [ "$n" = "$nframes" ] || fail "$d: the movie has $n frames, the straight run's $nframes"
    "$ffmpeg" -v error -i "$d/m.mp4" -f framemd5 - | grep -v '^#' > "$d.md5"
    differ=$(diff "$work/straight.md5" "$d.md5" | grep -c '^<')
    if [ "$2" = kill ]; then
        [ "$differ" = 0 ] || fail "$d: $differ decoded frames differ from the straight run's"
    else
        # at most the frames of one checkpoint interval (10 / 0.5 = 20) per stop
        [ "$differ" -le $((20 * $3)) ] || fail "$d: $differ decoded frames differ from the straight run's"
        "$ffmpeg" -v error -i "$work/straight/m.mp4" -i "$d/m.mp4" -lavfi "psnr=stats_file=$d.psnr" -f null - ||
            fail "$d: cannot compare the movies"
        low=$(awk '{ split($6, a, ":"); if (a[2] != "inf" && a[2] + 0 < 30) n++ } END { print n + 0 }' "$d.psnr")
        [ "$low" = 0 ] || fail "$d: $low frames below 30 dB PSNR against the straight run's"
    fi
    echo "  resumed: every CSV byte for byte, $n frames ($differ re-encoded from a key frame)"
}

# a file size limit (EFBIG) the run meets at its end (state.csv's third
# snapshot): exit 4, its checkpoint kept; resumed without the limit, the
# straight run's outputs
d="$work/efbig"
echo "efbig:"
(ulimit -f 200; run "$d") 2> "$d.err"; rc=$?
[ $rc = 4 ] && grep -q "File too large" "$d.err" || fail "$d: under ulimit -f 200: exit $rc: $(cat "$d.err")"
head -n 1 "$d/run.status" | grep -q '^failed: .*File too large' || fail "$d: run.status: $(cat "$d/run.status")"
[ -f "$d/checkpoint/state.anet" ] || fail "$d: a run that ran out of room lost its checkpoint"
echo "  exit 4 (File too large), its checkpoint kept"
resume "$d" kill

for case in int kill int2 killint; do
    d="$work/$case"
    echo "$case:"
    case $case in
    int) stop "$d" INT && resume "$d" int 1 ;;
    kill)
        if stop "$d" KILL; then
            # a movie part the checkpoint counts, gone: refused, the folder kept
            mv "$d/checkpoint/movie-0000.mp4" "$work/part0.mp4"
            "$anet" run --resume "$d" --quiet 2> "$d.gone" && fail "$d: resumed without a part of its movie"
            grep -q "the movie's part .*movie-0000.mp4 that the checkpoint counts is missing" "$d.gone" ||
                fail "$d: a missing part: $(cat "$d.gone")"
            mv "$work/part0.mp4" "$d/checkpoint/movie-0000.mp4"
            resume "$d" kill
        fi ;;
    int2) stop "$d" INT && { stop "$d" INT --resume; resume "$d" int 2; } ;;
    killint) stop "$d" KILL && { stop "$d" INT --resume; resume "$d" int 1; } ;;
    *) fail "no case $case" ;;
    esac
done
echo "resume_check.sh: all checks passed"
