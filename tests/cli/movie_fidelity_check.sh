#!/bin/sh
# movie_fidelity_check.sh ANET FFMPEG WORKDIR: the default movie settings
# keep the fidelity docs/movies.md ("Presets and crf") chose them for.
#
# The study's Mov1 frames (the built-in default scene's movie, 1280 x 720, a
# frame every 5 time units from t = 0 to 595: 120 frames of line art on
# white, the hardest of the study's three movies) are filmed twice by anet
# run: with the default outputs.movie.preset and crf, and losslessly (crf 0:
# the yuv420p frames x264 is given). ffmpeg's psnr filter compares the two
# as decoded (both yuv420p, no colour conversion): the luma PSNR (of the
# mean squared error over the frames, as ffmpeg averages) must reach the
# study's threshold, 45 dB (it measured 45.5 dB for veryfast at crf 9),
# and no frame may fall 5 dB below it (a broken frame; the study's worst
# was 42.5 dB). The default movie must not be the lossless one (a finite
# PSNR). About 10 s.
set -u
anet=$1; ffmpeg=$2; work=$3
threshold=45
fail() { echo "movie_fidelity_check.sh: $*" >&2; exit 1; }
rm -rf "$work"; mkdir -p "$work"

# film DIR [SET...]: the 120 frames into DIR/m.mp4, nothing else written
film() {
    d=$1; shift
    "$anet" run -o "$d" --quiet --set 'protocol.[0].time=595.0' \
        --set 'outputs={ movie = { file = "m.mp4"; every = 5.0; }; }' "$@" \
        > "$d.log" 2>&1 || { cat "$d.log" >&2; fail "anet run into $d failed"; }
}
film "$work/default"
film "$work/lossless" --set outputs.movie.crf=0 --set 'outputs.movie.preset="ultrafast"'
grep -q 'preset = "' "$work/default/resolved.scene" || fail "no preset in resolved.scene"
settings=$(sed -n 's/^ *\(preset = "[a-z]*";\|crf = [0-9]*;\).*/\1/p' \
    "$work/default/resolved.scene" | tr '\n' ' ')

stats=$work/psnr.log
log=$("$ffmpeg" -nostdin -hide_banner -i "$work/default/m.mp4" -i "$work/lossless/m.mp4" \
    -lavfi "[0:v]settb=1/30,setpts=N[a];[1:v]settb=1/30,setpts=N[b];[a][b]psnr=stats_file=$stats" \
    -f null - 2>&1) || { echo "$log" >&2; fail "ffmpeg failed"; }
mean=$(echo "$log" | sed -n 's/.*PSNR y:\([^ ]*\) .*/\1/p')
worst=$(awk '{ for (i = 1; i <= NF; i++) if ($i ~ /^psnr_y:/) { v = substr($i, 8) + 0;
    if (n == 0 || v < m) m = v; n++ } } END { if (n) printf "%d %.2f", n, m }' "$stats")
echo "movie_fidelity_check.sh: default movie settings: $settings"
echo "movie_fidelity_check.sh: PSNR Y against the lossless movie: $mean dB over" \
    "${worst%% *} frames, the worst frame ${worst#* } dB"
[ -n "$mean" ] && [ -n "$worst" ] || fail "no PSNR in ffmpeg's output"
[ "${worst%% *}" = 120 ] || fail "compared ${worst%% *} frames, not 120"
case $mean in inf | nan | -*) fail "PSNR $mean: the default movie is lossless or broken" ;; esac
awk -v m="$mean" -v t="$threshold" 'BEGIN { exit !(m + 0 >= t) }' ||
    fail "PSNR Y $mean dB: below the threshold $threshold dB"
awk -v w="${worst#* }" -v t="$threshold" 'BEGIN { exit !(w + 0 >= t - 5) }' ||
    fail "the worst frame's PSNR Y ${worst#* } dB: more than 5 dB below the threshold $threshold dB"
