#!/bin/sh
# render_check.sh ANET FFMPEG WORKDIR: anet render draws a run's pictures
# again from its trajectory, without simulating.
# - The tiny sheet writes a trajectory every 0.5 with two snapshots (links
#   at t = 5; links over the shaded stress at the end), a lattice heat map
#   and a movie of a frame every 0.5; anet render of its trajectory writes
#   the same PNGs byte for byte (and anet compare finds them the same) and
#   the same movie: every decoded frame the same, the first and last
#   compared with anet compare too (the run without checkpoints, so its
#   movie is one encoder's stream, as render's is);
# - with --set on a drawing key (a link colour) the snapshot changes;
# - from a trajectory every 2.0, a movie of a frame every 0.5 takes the
#   nearest frames, with a note saying so, and has the movie's frame count;
# - bad input, each exit 2 naming the fault: a scene of another network,
#   a trajectory cut short, no bonds file, a scene without pictures, a
#   file with HDF5's signature and nothing else, no trajectory given;
# - the same run with its trajectory in H5MD: the same PNGs byte for byte
#   and the same decoded movie frames; another network and a file cut short
#   refused (exit 2); a killed writer's file (read in SWMR mode) drawn from.
set -u
anet=$1; ffmpeg=$2; work=$3
ffprobe=$(dirname "$ffmpeg")/ffprobe
here=$(cd "$(dirname "$0")" && pwd)
scene=$here/tiny.scene
fail() { echo "render_check.sh: $*" >&2; exit 1; }
rm -rf "$work"; mkdir -p "$work"
pics='outputs.snapshot=({ file = "s.png"; at = 5.0; width = 320; height = 240; }, { file = "e.png"; width = 320; height = 240; color = "both"; })'
heat='outputs.heatmap=({ file = "h.png"; layout = "lattice"; })'
movie='outputs.movie={ file = "m.mp4"; every = 0.5; width = 160; height = 120; }'
frames() { "$ffprobe" -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$1"; }
# drawn_again RUN TRAJECTORY FILE R: a run into RUN with the pictures and
# outputs.trajectory = TRAJECTORY, drawn again from RUN/FILE into R: the
# PNGs byte for byte (and anet compare finds them the same), the movie's 71
# frames, every one decoded the same, the first and last compared by anet
# compare too
drawn_again() {
    run=$1; r=$4
    "$anet" run "$scene" -o "$work/$run" --quiet --set "outputs.trajectory=$2" \
        --set "$pics" --set "$heat" --set "$movie" --set outputs.checkpoint.enabled=false \
        2> /dev/null || fail "the run into $run failed"
    "$anet" render "$work/$run/$3" -o "$work/$r" 2> "$work/$r.err" ||
        fail "render of $run/$3 failed: $(cat "$work/$r.err")"
    grep -q "drew from 71 frames" "$work/$r.err" || fail "render's report: $(cat "$work/$r.err")"
    for f in s.png e.png h.png; do
        cmp -s "$work/$run/$f" "$work/$r/$f" || fail "$r/$f differs from the run's"
        "$anet" compare "$work/$run/$f" "$work/$r/$f" > /dev/null || fail "anet compare: $r/$f differs"
    done
    [ "$(frames "$work/$r/m.mp4")" = 71 ] || fail "$r/m.mp4 has $(frames "$work/$r/m.mp4") frames, expected 71"
    for d in $run $r; do
        "$ffmpeg" -v error -i "$work/$d/m.mp4" -f framemd5 - | grep -v '^#' > "$work/$d.md5"
        "$ffmpeg" -v error -y -i "$work/$d/m.mp4" -vf 'select=eq(n\,0)' -vframes 1 "$work/$d-first.png"
        "$ffmpeg" -v error -y -i "$work/$d/m.mp4" -vf 'select=eq(n\,70)' -vframes 1 "$work/$d-last.png"
    done
    cmp -s "$work/$run.md5" "$work/$r.md5" || fail "$r/m.mp4: the decoded frames differ from the run's"
    for f in first last; do
        "$anet" compare "$work/$run-$f.png" "$work/$r-$f.png" > /dev/null || fail "$r/m.mp4: the $f frame differs"
    done
}
drawn_again run '{ every = 0.5; }' trajectory.extxyz r
echo "from the trajectory: the snapshots and heat map byte for byte, the movie's 71 frames the same"

"$anet" render "$work/run/trajectory.extxyz" -o "$work/recoloured" --quiet \
    --set 'outputs.snapshot.[0].on_color="#00aa00"' || fail "render with a colour set failed"
"$anet" compare "$work/run/s.png" "$work/recoloured/s.png" > /dev/null && fail "a recoloured snapshot is the same"
echo "a link colour set: the snapshot changes"

"$anet" run "$scene" -o "$work/sparse" --quiet --set 'outputs.trajectory={ every = 2.0; }' 2> /dev/null ||
    fail "the sparse run failed"
"$anet" render "$work/sparse/trajectory.extxyz" -o "$work/rs" --set "$movie" 2> "$work/rs.err" ||
    fail "render of a sparse trajectory failed: $(cat "$work/rs.err")"
grep -q "fell between the trajectory's frames: each took the nearest frame, at most 1 time units away" "$work/rs.err" ||
    fail "no note of the nearest frames: $(cat "$work/rs.err")"
[ "$(frames "$work/rs/m.mp4")" = 71 ] || fail "the sparse movie has $(frames "$work/rs/m.mp4") frames"
echo "a sparse trajectory: the nearest frames, said so"

bad() { # bad NAME EXPECT ARGS...: exit 2 and a message holding EXPECT
    name=$1; expect=$2; shift 2
    "$anet" render "$@" -o "$work/bad" > /dev/null 2> "$work/$name.err"; rc=$?
    [ $rc = 2 ] && grep -q "$expect" "$work/$name.err" || fail "$name: exit $rc: $(cat "$work/$name.err")"
}
bad other "of another network" "$work/run/trajectory.extxyz" "$work/run/resolved.scene" --set network.rows=10
head -n 300 "$work/run/trajectory.extxyz" > "$work/cut.extxyz"
cp "$work/run/trajectory_bonds.csv" "$work/cut_bonds.csv"
bad cut "cut.extxyz:300: the frame of 144 nodes begun at line 293 ends after 6" "$work/cut.extxyz" "$work/run/resolved.scene"
cp "$work/run/trajectory.extxyz" "$work/alone.extxyz"
bad nobonds "cannot open the trajectory's bonds file" "$work/alone.extxyz" "$work/run/resolved.scene"
bad nopics "no pictures to draw" "$work/sparse/trajectory.extxyz"
printf '\211HDF\r\n\032\nnot a superblock' > "$work/fake.h5"
bad fakeh5 "fake.h5: cannot open as an H5MD trajectory" "$work/fake.h5" "$work/run/resolved.scene"
"$anet" render > /dev/null 2> "$work/none.err"; [ $? = 2 ] || fail "render without a trajectory did not exit 2"
echo "bad input: another network, a cut trajectory, no bonds file, no pictures, not HDF5, no trajectory: exit 2"

# H5MD: the same run with its trajectory in H5MD draws the same pictures
drawn_again h5 '{ file = "t.h5"; every = 0.5; }' t.h5 rh
bad h5other "another network" "$work/h5/t.h5" "$work/h5/resolved.scene" --set network.rows=10
head -c 4000 "$work/h5/t.h5" > "$work/cut.h5"
bad h5cut "cut.h5: cannot open as an H5MD trajectory: truncated file" "$work/cut.h5" "$work/h5/resolved.scene"
echo "from H5MD: the same snapshots, heat map and movie frames; another network, a cut file: exit 2"

# a sheet without active links (no link states in the file): drawn the same
"$anet" run "$scene" -o "$work/passive" --quiet --set activity.phi=0.0 \
    --set 'outputs.trajectory={ file = "t.h5"; every = 5.0; }' \
    --set 'outputs.snapshot=({ file = "s.png"; width = 320; height = 240; })' \
    --set outputs.checkpoint.enabled=false 2> /dev/null || fail "the passive run failed"
"$anet" render "$work/passive/t.h5" -o "$work/rp" --quiet 2> "$work/rp.err" ||
    fail "render of a passive sheet's H5MD failed: $(cat "$work/rp.err")"
cmp -s "$work/passive/s.png" "$work/rp/s.png" || fail "the passive sheet's snapshot differs"

# a killed writer's H5MD file (read in SWMR mode): every frame it holds
"$anet" run "$scene" -o "$work/killed" --quiet --set 'protocol.[0].time=1.0e6' \
    --set 'outputs.trajectory={ file = "t.h5"; every = 0.5; }' --set outputs.checkpoint.enabled=false \
    > /dev/null 2>&1 &
pid=$!
i=0
while [ $i -lt 300 ]; do
    [ -s "$work/killed/t.h5" ] && [ "$(stat -c %s "$work/killed/t.h5")" -gt 200000 ] && break
    sleep 0.1; i=$((i + 1))
done
kill -9 $pid; wait $pid 2> /dev/null
"$anet" render "$work/killed/t.h5" "$work/killed/resolved.scene" -o "$work/rk" \
    --set 'outputs.snapshot=({ file = "k.png"; at = 5.0; width = 320; height = 240; })' \
    2> "$work/rk.err" || fail "render of a killed writer's H5MD failed: $(cat "$work/rk.err")"
grep -q "drew from [1-9][0-9]* frames" "$work/rk.err" && [ -s "$work/rk/k.png" ] ||
    fail "render of a killed writer's H5MD: $(cat "$work/rk.err")"
echo "a killed writer's H5MD trajectory: $(sed -n 's/.*drew from \([0-9]*\) frames.*/\1/p' "$work/rk.err") frames drawn from"
echo "render_check.sh: all checks passed"
