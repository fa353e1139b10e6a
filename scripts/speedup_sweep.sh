#!/bin/sh
# speedup_sweep.sh [-o DIR] [-s SEEDS] [-j JOBS] [-x KEY=VALUE]... [-a] [ANET]
#
# The long, opt-in validation behind docs/methods.md "Speed-up for the
# study's sweeps": the steady-state sweep of the 50 x 50 active core
# (scenes/sweep_core.scene at f = 0.5, 1, 2, 4, 6, each force run 20000 time
# units from the previous one, Rg averaged from 18000) by the study's heun at
# dt = 0.01 (the reference) and by faster set-ups, each over SEEDS switching
# seeds (default 3). For every set-up and force it writes the mean Rg over
# the seeds with its 95 % confidence interval (Student t), the difference
# from the reference, whether that difference lies within the combined
# interval, and the CPU time per seed and its ratio to the reference's:
# DIR/speedup.csv, DIR/speedup.png and .svg (Rg against f, one curve per
# set-up, drawn by gnuplot) and a table on stdout. About 30 minutes of CPU
# for 3 seeds on this project's 2-core machine (JOBS runs at once, default
# 1). -x adds a --set to every run, after the set-up's own (the test
# tests/cli/speedup_check.sh runs it on a 12 x 12 sheet for a few time
# units). -a only analyses the runs already in DIR (NAME.sSEED/summary.csv
# and NAME.sSEED.cpu, the CPU seconds). Needs the built anet (default
# ./build/anet) and gnuplot.
set -eu

out=speedup
seeds=3
jobs=1
extra=
analyse_only=0
while [ $# -gt 0 ]; do
    case $1 in
    -a) analyse_only=1; shift ;;
    -o) out=$2; shift 2 ;;
    -x) extra="$extra $2"; shift 2 ;;
    -s) seeds=$2; shift 2 ;;
    -j) jobs=$2; shift 2 ;;
    -*) echo "speedup_sweep.sh: unknown option $1" >&2; exit 2 ;;
    *) break ;;
    esac
done
anet=${1:-./build/anet}
here=$(cd "$(dirname "$0")/.." && pwd)
scene=$here/scenes/sweep_core.scene
case $seeds in '' | *[!0-9]* | 0) echo "speedup_sweep.sh: -s needs a whole number >= 1" >&2; exit 2 ;; esac
case $jobs in '' | *[!0-9]* | 0) echo "speedup_sweep.sh: -j needs a whole number >= 1" >&2; exit 2 ;; esac
[ -x "$anet" ] || { echo "speedup_sweep.sh: $anet: not an executable (build first)" >&2; exit 2; }
command -v gnuplot > /dev/null || { echo "speedup_sweep.sh: gnuplot not found" >&2; exit 2; }
mkdir -p "$out"

# name | title (no commas) | --set arguments (the forces and outputs are common)
cases='ref|heun dt 0.01 (the study)|
rkc02|rkc dt 0.2|dynamics.method="rkc" dynamics.dt=0.2
rkc05|rkc dt 0.5|dynamics.method="rkc" dynamics.dt=0.5
short|heun dt 0.01 for 2000 per force|protocol.[0].time=2000.0 protocol.[0].average_from=1000.0
meanfield|mean-field heun dt 0.01|activity.switching="mean-field"
relax|relax (quasi-static mean field)|dynamics.method="relax" activity.switching="mean-field" dynamics.dt=0.1 protocol.[0].time=200.0 protocol.[0].average_from=190.0'

# one run: NAME SEED SETS...
run_one() {
    name=$1; seed=$2; shift 2
    dir=$out/$name.s$seed
    set -- --set 'protocol.[0].force=[0.5, 1.0, 2.0, 4.0, 6.0]' \
        --set 'outputs={ summary = { file = "summary.csv"; every = 1.0; }; }' \
        --set "activity.seed=$seed" "$@"
    for x in $extra; do set -- "$@" --set "$x"; done
    # the children's user CPU time, from the shell's `times` (no extra package)
    res=$( ("$anet" run "$scene" -o "$dir" --quiet "$@" > "$dir.log" 2>&1 || echo "FAILED $?"
        times) | tail -n 2)
    case $res in *FAILED*)
        echo "speedup_sweep.sh: $name seed $seed failed:" >&2; cat "$dir.log" >&2; exit 1 ;;
    esac
    echo "$res" | tail -n 1 | awk '{split($1, a, /[ms]/); printf "%.3f\n", 60 * a[1] + a[2]}' \
        > "$dir.cpu"
    echo "$name seed $seed: $(cat "$dir.cpu") s CPU"
}

n_running=0
[ $analyse_only = 1 ] || echo "$cases" | while IFS='|' read -r name title sets; do
    k=1
    n=$seeds
    case $name in meanfield | relax) n=1 ;; esac # deterministic: one run
    while [ $k -le "$n" ]; do
        args=
        for s in $sets; do args="$args --set $s"; done
        # shellcheck disable=SC2086
        if [ "$jobs" -gt 1 ]; then
            run_one "$name" "$k" $args &
            n_running=$((n_running + 1))
            if [ $n_running -ge "$jobs" ]; then wait; n_running=0; fi
        else
            run_one "$name" "$k" $args
        fi
        k=$((k + 1))
    done
    wait
done

# mean, 95 % t interval over seeds, per case and force; then against ref
echo "$cases" | awk -F'|' '{print $1 "|" $2}' > "$out/cases.txt"
for f in "$out"/*.s*/summary.csv; do
    d=$(dirname "$f"); b=$(basename "$d"); name=${b%.s*}
    cpu=$(cat "$d.cpu")
    awk -F, -v name="$name" -v cpu="$cpu" 'NR > 1 {print name "," $2 "," $5 "," cpu}' "$f"
done > "$out/rows.csv"
awk -F, -v casefile="$out/cases.txt" '
BEGIN {
    # two-sided 95 % Student t quantiles, dof 1..10 (standard tables)
    split("12.706 4.303 3.182 2.776 2.571 2.447 2.365 2.306 2.262 2.228", tq, " ")
    while ((getline line < casefile) > 0) {
        split(line, p, "|"); order[++nc] = p[1]; title[p[1]] = p[2]
    }
}
{
    key = $1 SUBSEP $2; n[key]++; s[key] += $3; s2[key] += $3 * $3
    forces[$2] = 1; cpu[$1] += $4; runs[$1]++
}
END {
    nf = 0; for (f in forces) fl[++nf] = f + 0
    for (i = 1; i <= nf; i++) for (j = i + 1; j <= nf; j++) if (fl[j] < fl[i]) { t = fl[i]; fl[i] = fl[j]; fl[j] = t }
    for (k in n) {
        m[k] = s[k] / n[k]
        v = n[k] > 1 ? (s2[k] - n[k] * m[k] * m[k]) / (n[k] - 1) : 0
        ci[k] = n[k] > 1 ? tq[n[k] - 1 > 10 ? 10 : n[k] - 1] * sqrt(v > 0 ? v : 0) / sqrt(n[k]) : 0
    }
    print "case,title,force,seeds,rg_mean,rg_ci95,diff_from_ref,agrees,cpu_per_seed_s,speedup"
    refcpu = cpu["ref"] / runs["ref"]
    for (c = 1; c <= nc; c++) {
        name = order[c]; if (!(name in runs)) continue
        per = cpu[name] / runs[name]
        for (i = 1; i <= nf; i++) {
            k = name SUBSEP fl[i]; r = "ref" SUBSEP fl[i]
            if (!(k in n)) continue
            d = m[k] - m[r]; tol = sqrt(ci[k] ^ 2 + ci[r] ^ 2)
            printf "%s,%s,%g,%d,%.6g,%.3g,%.3g,%s,%.3g,%.3g\n", name, title[name], fl[i], n[k], m[k], ci[k], d, (d <= tol && -d <= tol) ? "yes" : "no", per, refcpu / per
        }
    }
}' "$out/rows.csv" > "$out/speedup.csv.tmp"
mv "$out/speedup.csv.tmp" "$out/speedup.csv"

# the chart: Rg against f, the seeds' 95 % intervals as error bars
{
    echo 'set datafile separator ","'
    echo 'set xlabel "f (K b)"; set ylabel "steady-state Rg (b)"; set grid'
    echo 'set key inside right top; set logscale x; set xrange [0.4:7]'
    echo "set title \"scenes/sweep_core.scene at f = 0.5 .. 6${extra:+ (with$extra)}: Rg by set-up, 95 % CI over seeds\" noenhanced font \",9\""
    printf 'plot '
    sep=
    i=0
    while IFS='|' read -r name title; do
        i=$((i + 1))
        printf '%s"%s" using ($3*(1+0.02*%d)):(strcol(1) eq "%s" ? $5 : NaN):6 every ::1 with yerrorlines title "%s (%s)"' \
            "$sep" "$out/speedup.csv" "$i" "$name" "$title" \
            "$(awk -F, -v n="$name" '$1 == n {printf "%.3gx", $10; exit}' "$out/speedup.csv")"
        sep=', '
    done < "$out/cases.txt"
    echo
} > "$out/speedup.gp"
for fmt in png svg; do
    term="pngcairo size 1000,600"
    [ $fmt = svg ] && term="svg size 1000,600"
    gnuplot -e "set terminal $term; set output '$out/speedup.$fmt.tmp'" "$out/speedup.gp"
    mv "$out/speedup.$fmt.tmp" "$out/speedup.$fmt"
done
awk -F, '{printf "%-10s %-6s %-5s %-10s %-9s %-10s %-6s %-10s %s\n", $1, $3, $4, $5, $6, $7, $8, $9, $10}' "$out/speedup.csv"
echo "wrote $out/speedup.csv, speedup.png, speedup.svg"
