#!/bin/sh
# movie_presets.sh [-o DIR] [-n FRAMES] [-r REPS] [-p PRESETS] [-c CRFS]
#                  [-s PRESET:CRF,...] [-t THREADS] [-T DB] [-m PRESET,CRF[,LABEL]]
#                  [-a] [BUILD]
#
# The x264 preset and crf study of anet's movies (docs/movies.md "Presets
# and crf"): the encode speed, the file size and the fidelity of every
# preset x crf on the project's own frames, one chart.
#
# 1. Frames: FRAMES frames (default 120, a frame every 5 time units from
#    t = 0, the scenes' own spacing) of three movies at 1280 x 720, drawn by
#    anet's own run and taken as they are handed to the encoder
#    (BUILD/movie_presets frames: RGBA PNGs, DIR/frames/NAME/):
#      mov1    the built-in default scene (Mov1, active core, links)
#      mov2    scenes/mov2_active_periphery.scene (Mov2, links)
#      stress  Mov1 with outputs.movie.color = "stress" (shaded triangles)
#    The same runs write their movie losslessly (crf 0: x264's lossless
#    mode), DIR/frames/NAME/run/lossless.mp4: the yuv420p frames anet's
#    colour conversion (libswscale, BT.709, limited range) gives the
#    encoder, the reference of the fidelity. It is checked against
#    ffmpeg's conversion of the PNGs with anet's settings (PSNR inf:
#    the same bytes). Frames already in DIR are used again.
# 2. Encoding: every movie x preset x crf (or x the -s settings) x threads
#    REPS times (default 3), interleaved and shuffled, through
#    src/io/movie.h as anet films (BUILD/movie_presets encode):
#    DIR/encode.csv, one row per encode (wall seconds from the first frame
#    to the close, the process's CPU seconds, bytes), the movies in DIR/mp4/.
# 3. Fidelity: each movie decoded against the lossless reference, both
#    yuv420p as decoded (no colour conversion in the comparison), by
#    ffmpeg's psnr and ssim filters: DIR/fidelity.csv. Also the fidelity
#    of the lossless movie to the RGBA frames, in RGB (what 4:2:0 alone
#    loses, the same for every setting): DIR/floor.csv.
# 4. DIR/movie_presets.csv, one row per movie x preset x crf x threads:
#    fps (wall clock, median over the repetitions, with the least and the
#    most), CPU ms per frame (median), bytes, bytes per frame, kbit/s at
#    the movie's 30 fps, PSNR (Y: of the mean squared error over the frames,
#    as ffmpeg averages; Y min: the worst frame; all planes), SSIM (Y, all
#    planes, and all planes in dB); DIR/frontier.csv: the settings whose
#    PSNR Y reaches DB (default 45) on every movie that no other such
#    setting beats in both CPU time and size (summed over the movies; CPU
#    time, as the wall clock of a shared machine varies far more between
#    runs); the charts DIR/movie_presets.png and .svg (gnuplot): PSNR Y
#    against encode frames per CPU second and against bytes per frame, a
#    panel per movie, a curve per preset, the build's default setting
#    (`anet help scene`) and -m's marked.
#
# -a analyses what DIR holds (steps 3 and 4; the fidelity is measured
# again only if DIR/fidelity.csv lacks a movie). Defaults: presets
# ultrafast,superfast,veryfast,faster,fast,medium,slow; crfs
# 8,9,10,12,14,17,20,23,26,30; threads 0 (anet's: x264's choice). Takes
# about 45 minutes on this project's 2-core machine shared with other
# sessions (the 630 encodes about 40 of them, serial; the fidelity two
# ffmpeg at a time, about 4). Needs the build (default ./build, with
# BUILD/movie_presets and BUILD/anet), ffmpeg and gnuplot.
set -eu

out=movie_presets
frames=120
reps=3
presets=ultrafast,superfast,veryfast,faster,fast,medium,slow
crfs=8,9,10,12,14,17,20,23,26,30
threads=0
threshold=45
settings=
mark=
mark_label=
analyse_only=0
while [ $# -gt 0 ]; do
    case $1 in
    -a) analyse_only=1; shift ;;
    -o) out=$2; shift 2 ;;
    -n) frames=$2; shift 2 ;;
    -r) reps=$2; shift 2 ;;
    -p) presets=$2; shift 2 ;;
    -c) crfs=$2; shift 2 ;;
    -s) settings=$2; shift 2 ;;
    -t) threads=$2; shift 2 ;;
    -T) threshold=$2; shift 2 ;;
    -m) mark=${2%%,*},$(echo "$2" | cut -d, -f2); mark_label=$(echo "$2" | cut -s -d, -f3-)
        shift 2 ;;
    -*) echo "movie_presets.sh: unknown option $1" >&2; exit 2 ;;
    *) break ;;
    esac
done
build=${1:-./build}
here=$(cd "$(dirname "$0")/.." && pwd)
tool=$build/movie_presets
case $frames in '' | *[!0-9]* | 0) echo "movie_presets.sh: -n needs a whole number >= 1" >&2; exit 2 ;; esac
case $reps in '' | *[!0-9]* | 0) echo "movie_presets.sh: -r needs a whole number >= 1" >&2; exit 2 ;; esac
[ -x "$tool" ] || { echo "movie_presets.sh: $tool: not an executable (build first)" >&2; exit 2; }
for p in ffmpeg gnuplot; do
    command -v $p > /dev/null || { echo "movie_presets.sh: $p not found" >&2; exit 2; }
done
mkdir -p "$out/frames" "$out/mp4"
start=$(date +%s)

# name | scene ("" for the built-in default) | --set arguments of its own
movies="mov1|||
mov2|$here/scenes/mov2_active_periphery.scene|
stress||outputs.movie.color=\"stress\""

# ---- 3. fidelity (the function: the step is below) -------------------------
# one movie against its reference: a CSV row movie,preset,crf,threads,
# frames compared, PSNR y u v all, PSNR y of the worst frame, SSIM Y U V all
fidelity_one() {
    f=$1
    b=$(basename "$f" .mp4)
    name=${b%%_*}
    rest=${b#*_}
    preset=${rest%%_*}
    rest=${rest#*_crf}
    crf=${rest%%_*}
    thr=${rest#*_t}
    ref=$out/frames/$name/run/lossless.mp4
    stats=$out/mp4/.$b.psnr
    log=$(ffmpeg -nostdin -hide_banner -i "$f" -i "$ref" -lavfi "[0:v]settb=1/30,setpts=N[e];\
[1:v]settb=1/30,setpts=N,split[r1][r2];[e][r1]psnr=stats_file=$stats[p];[p][r2]ssim" \
        -f null - 2>&1)
    psnr=$(echo "$log" | sed -n 's/.*PSNR y:\([^ ]*\) u:\([^ ]*\) v:\([^ ]*\) average:\([^ ]*\) .*/\1,\2,\3,\4/p')
    ssim=$(echo "$log" | sed -n 's/.*SSIM Y:\([^ ]*\) .*U:\([^ ]*\) .*V:\([^ ]*\) .*All:\([^ ]*\) .*/\1,\2,\3,\4/p')
    worst=$(awk '{for (i = 1; i <= NF; i++) if ($i ~ /^psnr_y:/) { v = substr($i, 8);
        if (n == 0 || v + 0 < m) m = v + 0; n++ } } END { printf "%d,%.4f", n, m }' "$stats")
    rm -f "$stats"
    [ -n "$psnr" ] && [ -n "$ssim" ] || { echo "movie_presets.sh: $f: no PSNR/SSIM" >&2; return 1; }
    echo "$name,$preset,$crf,$thr,${worst%%,*},$psnr,${worst#*,},$ssim"
}
if [ "${MOVIE_PRESETS_ONE:-}" != "" ]; then # the worker of the parallel step below
    fidelity_one "$MOVIE_PRESETS_ONE"
    exit
fi

# ---- 1. the frames and the lossless reference ----------------------------
if [ $analyse_only = 0 ]; then
    echo "$movies" | while IFS='|' read -r name scene sets; do
        dir=$out/frames/$name
        last=$(printf '%s/frame_%04d.png' "$dir" $((frames - 1)))
        beyond=$(printf '%s/frame_%04d.png' "$dir" "$frames")
        if [ -f "$last" ] && [ ! -f "$beyond" ] && [ -f "$dir/run/lossless.mp4" ]; then
            echo "$name: $frames frames already in $dir"
            continue
        fi
        rm -rf "$dir"
        set -- --set "protocol.[0].time=$(((frames - 1) * 5)).0" --set outputs.movie.every=5.0 \
            --set 'outputs.movie.file="lossless.mp4"' --set outputs.movie.crf=0 \
            --set 'outputs.movie.preset="ultrafast"'
        [ -z "$sets" ] || set -- "$@" --set "$sets"
        [ -z "$scene" ] || set -- "$scene" "$@"
        "$tool" frames "$dir" "$@" > "$dir.log" 2>&1 ||
            { echo "movie_presets.sh: the frames of $name failed:" >&2; cat "$dir.log" >&2; exit 1; }
        echo "$name: $(cat "$dir.log")"
    done
    # the reference is the encoder's input: ffmpeg's conversion of the PNGs
    # with anet's settings gives the same bytes as the lossless movie
    for name in mov1 mov2 stress; do
        dir=$out/frames/$name
        check=$(ffmpeg -nostdin -hide_banner -i "$dir/run/lossless.mp4" -framerate 30 \
            -i "$dir/frame_%04d.png" -lavfi "[1:v]scale=out_color_matrix=bt709:out_range=tv:\
flags=bilinear+accurate_rnd,format=yuv420p,settb=1/30,setpts=N[r];[0:v]settb=1/30,setpts=N[e];\
[e][r]psnr" -f null - 2>&1 | sed -n 's/.*PSNR y:\([^ ]*\) u:\([^ ]*\) v:\([^ ]*\) .*/\1 \2 \3/p')
        [ "$check" = "inf inf inf" ] || {
            echo "movie_presets.sh: $name: the lossless movie is not the PNGs in yuv420p" \
                "(PSNR y u v: ${check:-none})" >&2
            exit 1
        }
        echo "$name: the lossless movie is the frames in anet's yuv420p (PSNR inf)"
    done

    # ---- 2. the encodes ---------------------------------------------------
    if [ -n "$settings" ]; then
        echo "encoding: settings $settings, threads $threads, $reps repetitions"
        set -- --settings "$settings"
    else
        echo "encoding: presets $presets, crfs $crfs, threads $threads, $reps repetitions"
        set -- --presets "$presets" --crfs "$crfs"
    fi
    "$tool" encode "$@" --threads "$threads" --reps "$reps" \
        --keep "$out/mp4" mov1="$out/frames/mov1" mov2="$out/frames/mov2" \
        stress="$out/frames/stress" > "$out/encode.csv"
    echo "encoding took $(($(date +%s) - start)) s so far"
fi
[ -s "$out/encode.csv" ] || { echo "movie_presets.sh: no $out/encode.csv" >&2; exit 1; }

# ---- 3. fidelity ------------------------------------------------------------
n_mp4=$(ls "$out"/mp4/*.mp4 | wc -l)
if [ $analyse_only = 1 ] && [ -f "$out/fidelity.csv" ] &&
    [ "$(($(wc -l < "$out/fidelity.csv") - 1))" = "$n_mp4" ]; then
    echo "fidelity: $out/fidelity.csv has the $n_mp4 movies already"
else
echo "fidelity: $n_mp4 movies against the lossless references"
{
    echo "movie,preset,crf,threads,frames,psnr_y,psnr_u,psnr_v,psnr_all,psnr_y_min,ssim_y,ssim_u,ssim_v,ssim_all"
    ls "$out"/mp4/*.mp4 | xargs -P 2 -I '{}' env MOVIE_PRESETS_ONE='{}' \
        sh "$0" -o "$out" "$build" | sort -t, -k1,1 -k2,2 -k3,3n -k4,4n
} > "$out/fidelity.csv.tmp"
mv "$out/fidelity.csv.tmp" "$out/fidelity.csv"
fi
# the 4:2:0 floor: the lossless movie against the RGBA frames, in RGB
{
    echo "movie,psnr_r,psnr_g,psnr_b,psnr_rgb"
    for name in mov1 mov2 stress; do
        dir=$out/frames/$name
        ffmpeg -nostdin -hide_banner -i "$dir/run/lossless.mp4" -framerate 30 -i "$dir/frame_%04d.png" \
            -lavfi "[0:v]scale=in_color_matrix=bt709:in_range=tv:out_range=pc:\
flags=bilinear+accurate_rnd,format=gbrp,settb=1/30,setpts=N[e];[1:v]format=gbrp,settb=1/30,\
setpts=N[r];[e][r]psnr" -f null - 2>&1 |
            sed -n "s/.*PSNR r:\([^ ]*\) g:\([^ ]*\) b:\([^ ]*\) average:\([^ ]*\) .*/$name,\1,\2,\3,\4/p"
    done
} > "$out/floor.csv"

# ---- 4. the table, the frontier and the charts ------------------------------
awk -F, -v fidelity="$out/fidelity.csv" '
function median(s,    n, v, i, j, t) {
    n = split(s, v, " ")
    for (i = 2; i <= n; i++)
        for (j = i; j > 1 && v[j - 1] + 0 > v[j] + 0; j--) { t = v[j]; v[j] = v[j - 1]; v[j - 1] = t }
    lo = v[1]; hi = v[n]
    return n % 2 ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2
}
BEGIN {
    while ((getline line < fidelity) > 0) {
        split(line, f, ",")
        if (f[1] == "movie") continue
        k = f[1] "," f[2] "," f[3] "," f[4]
        fid[k] = f[6] "," f[10] "," f[9] "," f[11] "," f[14]
        sdb[k] = f[14] >= 1 ? "inf" : sprintf("%.3f", -10 * log(1 - f[14]) / log(10))
        nfr[k] = f[5]
    }
}
NR == 1 { next }
{
    k = $1 "," $2 "," $3 "," $4
    if (!(k in seen)) { seen[k] = 1; order[++n] = k; frames[k] = $6 }
    fps[k] = fps[k] " " $10
    cpu[k] = cpu[k] " " (1e3 * $11 / $6)
    if (k in bytes && bytes[k] != $13) differ[k] = 1
    bytes[k] = $13
}
END {
    for (i = 1; i <= n; i++) {
        k = order[i]
        if (!(k in fid)) { print "movie_presets.sh: no fidelity for " k > "/dev/stderr"; exit 1 }
        if (nfr[k] != frames[k]) {
            print "movie_presets.sh: " k ": " nfr[k] " frames compared, not " frames[k] > "/dev/stderr"
            exit 1
        }
        if (k in differ) print "movie_presets.sh: note: " k ": the repetitions differ in size" > "/dev/stderr"
        m = median(fps[k]); flo = lo; fhi = hi
        c = median(cpu[k])
        printf "%s,%d,%.1f,%.1f,%.1f,%.2f,%d,%.0f,%.1f,%s,%s\n", k, frames[k], m, flo, fhi, c,
               bytes[k], bytes[k] / frames[k], 8 * bytes[k] / frames[k] * 30 / 1000, fid[k], sdb[k]
    }
}' "$out/encode.csv" | sort -t, -k1,1 -k2,2 -k3,3n -k4,4n > "$out/movie_presets.csv.rows"
{
    echo "movie,preset,crf,threads,frames,fps,fps_min,fps_max,cpu_ms_per_frame,bytes,bytes_per_frame,\
kbit_per_s,psnr_y,psnr_y_min,psnr_all,ssim_y,ssim_all,ssim_all_db"
    cat "$out/movie_presets.csv.rows"
} > "$out/movie_presets.csv.tmp"
rm "$out/movie_presets.csv.rows"
mv "$out/movie_presets.csv.tmp" "$out/movie_presets.csv"

# The frontier: settings (preset, crf, threads) whose PSNR Y reaches the
# threshold on every movie; of those, the ones no other beats in both the
# CPU time to encode the three movies and their total size (CPU time: on a
# shared machine the wall clock of runs at different moments differs by up
# to 2x, the CPU time per frame by about 10%).
awk -F, -v thr="$threshold" '
NR == 1 { next }
{
    k = $2 "," $3 "," $4
    if (!(k in ok)) { ok[k] = 1; keys[++n] = k }
    if ($13 + 0 < thr) ok[k] = 0
    if (!(k in worst) || $13 + 0 < worst[k] + 0) worst[k] = $13
    t[k] += $5 * $9 / 1000   # CPU seconds for the movie (median CPU ms a frame)
    w[k] += $5 / $6          # wall seconds at the median fps
    fr[k] += $5
    b[k] += $10
    p[k] = p[k] sprintf(",%s", $13)
}
END {
    for (i = 1; i <= n; i++) {
        a = keys[i]
        if (!ok[a]) continue
        dominated = 0
        for (j = 1; j <= n && !dominated; j++) {
            c = keys[j]
            if (j == i || !ok[c]) continue
            if (t[c] <= t[a] && b[c] <= b[a] && (t[c] < t[a] || b[c] < b[a])) dominated = 1
        }
        if (!dominated)
            printf "%s,%.1f,%.2f,%d,%s%s\n", a, fr[a] / w[a], 1000 * t[a] / fr[a], b[a], worst[a], p[a]
    }
}' "$out/movie_presets.csv" | sort -t, -k5,5g > "$out/frontier.csv.rows"
{
    echo "preset,crf,threads,fps_all,cpu_ms_per_frame_all,bytes_all,psnr_y_worst,psnr_y_mov1,psnr_y_mov2,\
psnr_y_stress"
    cat "$out/frontier.csv.rows"
} > "$out/frontier.csv"
rm "$out/frontier.csv.rows"

# the chart's data: a block per movie and preset (gnuplot's index), crf ascending
if [ -n "$settings" ]; then # the presets of the settings, in their order
    presets=$(echo "$settings" | tr ',' '\n' | sed 's/:.*//' | awk '!seen[$0]++' | paste -sd, -)
fi
plist=$(echo "$presets" | tr ',' ' ')
{
    for name in mov1 mov2 stress; do
        for p in $plist; do
            echo "# $name $p: crf fps bytes_per_frame psnr_y ssim_all_db"
            awk -F, -v m="$name" -v p="$p" -v t="${threads%%,*}" \
                '$1 == m && $2 == p && $4 == t { print $3, 1000 / $9, $11, $13, $18 }' \
                "$out/movie_presets.csv"
            printf '\n\n'
        done
    done
} > "$out/movie_presets.dat"
np=$(echo "$plist" | wc -w)
# the crf labels go on the veryfast curve (the first preset's without it)
lab=1
i=1
for p in $plist; do
    [ "$p" != veryfast ] || lab=$i
    i=$((i + 1))
done
# the settings marked: the build's default (anet help scene) and -m's
default=$("$build/anet" help scene 2> /dev/null | awk -F'|' '
    /`outputs.movie.preset`/ { p = $4 } /`outputs.movie.crf`/ { c = $4 }
    END { gsub(/[ `"]/, "", p); gsub(/[ `]/, "", c); if (p != "" && c != "") print p "," c }')
{
    for name in mov1 mov2 stress; do
        for mk in ${default:+"$default"} ${mark:+"$mark"}; do
            awk -F, -v m="$name" -v p="${mk%,*}" -v c="${mk#*,}" -v t="${threads%%,*}" \
                '$1 == m && $2 == p && $3 == c && $4 == t { print 1000 / $9, $11, $13 }' \
                "$out/movie_presets.csv"
            printf '\n\n'
        done
    done
} > "$out/movie_presets_marks.dat"
nmarks=0
[ -z "$default" ] || nmarks=$((nmarks + 1))
[ -z "$mark" ] || nmarks=$((nmarks + 1))
cat > "$out/movie_presets.gp" << EOF
# movie_presets.sh: the chart of movie_presets.csv (run in its folder: gnuplot movie_presets.gp)
np = $np
lab = $lab
thr = $threshold
nmarks = $nmarks
array P[$np] = [$(echo "$plist" | sed 's/\([a-z]*\)/"\1"/g; s/" "/", "/g')]
array MK[2] = ["${default:+anet's default: $(echo "$default" | sed 's/,/ crf /')}", "${mark:+$(echo "$mark" | sed 's/,/ crf /')}${mark_label:+ ($mark_label)}"]
if (MK[1] eq "") { MK[1] = MK[2] }
array M[3] = ["Mov1: links, active core", "Mov2: links, active periphery", "Mov1, color = stress"]
do for [t = 1:2] {
    if (t == 1) { set terminal pngcairo size 1500,960 font 'DejaVu Sans,11'; set output 'movie_presets.png' }
    if (t == 2) { set terminal svg size 1500,960 font 'DejaVu Sans,11'; set output 'movie_presets.svg' }
    reset
    set multiplot title "x264 preset and crf on anet's frames ($frames frames of 1280 x 720, 30 fps, threads ${threads%%,*}): PSNR Y against the lossless yuv420p; labels: crf" font ',13'
    set lmargin 9
    set rmargin 2
    set tmargin 2
    set bmargin 3.5
    set grid
    set logscale x
    set ylabel 'PSNR Y (dB)' offset 1,0
    # the threshold always in sight
    set yrange [*<thr-1:thr+1<*]
    set arrow 1 from graph 0, first thr to graph 1, first thr nohead dt 2 lc 'black' lw 1 front
    unset key
    do for [row = 1:2] {
        do for [m = 1:3] {
            set origin (m - 1) / 3.0, (row == 1 ? 0.43 : 0.0)
            set size 1 / 3.0, 0.43
            set title M[m]
            if (row == 1) { set xlabel 'encode frames per CPU second (median)'; set format x '%g'; xc = 1; xd = 2 }
            if (row == 2) { set xlabel 'bytes per frame'; set format x '%.0s%c'; xc = 2; xd = 3 }
            plot for [p = 1:np] 'movie_presets.dat' index ((m - 1) * np + p - 1) using xd:4 \\
                     with linespoints lw 1.5 pt (p + 3) ps 0.9, \\
                 'movie_presets.dat' index ((m - 1) * np + lab - 1) using xd:4:(sprintf('%d', \$1)) \\
                     with labels offset char 0,0.8 font ',8', \\
                 for [k = 1:nmarks] 'movie_presets_marks.dat' index ((m - 1) * nmarks + k - 1) \\
                     using xc:3 with points pt (k == 1 ? 6 : 12) ps 2.6 lw 2 lc 'black'
        }
    }
    # the key, in two strips of its own under the title: the presets, the marks
    unset border
    unset tics
    unset xlabel
    unset ylabel
    unset title
    unset grid
    unset arrow
    unset logscale
    set xrange [0:1]
    set yrange [0:1]
    set key center center horizontal maxrows 1 samplen 2.5
    set origin 0, 0.905
    set size 1, 0.04
    plot for [p = 1:np] NaN with linespoints lw 1.5 pt (p + 3) ps 0.9 title P[p]
    set origin 0, 0.865
    plot for [k = 1:nmarks] NaN with points pt (k == 1 ? 6 : 12) ps 2.2 lw 2 lc 'black' title MK[k], \\
         NaN with lines dt 2 lc 'black' lw 1 title sprintf('threshold %g dB', thr)
    unset multiplot
    unset output
}
EOF
(cd "$out" && gnuplot movie_presets.gp)

echo
echo "movie_presets.csv (fps: median of $reps; PSNR Y in dB against the lossless yuv420p):"
awk -F, 'NR > 1 { printf "%-7s %-9s crf %2s  %6.1f fps  %8.0f B/frame  PSNR Y %6s (worst frame %s)  SSIM %s\n",
    $1, $2, $3, $6, $11, $13, $14, $16 }' "$out/movie_presets.csv"
echo
echo "4:2:0 alone (the lossless movie against the RGBA frames, in RGB):"
awk -F, 'NR > 1 { printf "%-7s PSNR RGB %s dB (r %s, g %s, b %s)\n", $1, $5, $2, $3, $4 }' "$out/floor.csv"
echo
echo "frontier at PSNR Y >= $threshold dB on every movie (fps, CPU ms a frame, bytes: the three movies):"
cat "$out/frontier.csv"
[ "$(wc -l < "$out/frontier.csv")" -gt 1 ] ||
    echo "(none: no setting reached $threshold dB on every movie; lower crf, or -T)"
echo
echo "took $(($(date +%s) - start)) s; wrote $out/movie_presets.csv, frontier.csv, fidelity.csv," \
    "floor.csv, movie_presets.png and .svg"
