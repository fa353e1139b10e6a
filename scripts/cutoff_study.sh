#!/bin/sh
# cutoff_study.sh [-o DIR] [-s SEEDS] [-j JOBS] [-T TIME] [-A AVERAGE_FROM]
#                 [-c CUTOFFS] [-f FORCES] [-p PATTERNS] [-x KEY=VALUE]... [-a] [ANET]
#
# The long, opt-in measurement behind docs/methods.md "Choosing the soft
# length": does a soft length of the active force (activity.cutoff) move the
# study's steady states? Every pattern of the study (scenes/sweep_PATTERN.scene:
# 50 x 50, phi ~ 0.2) is run from the flat sheet at every force, for every
# switching seed 1..SEEDS, with every soft length in CUTOFFS, by the study's
# recipe (heun, dt = 0.01, telegraph switching; dynamics.allow_unstable =
# true so that the bare law's chatter never stops a run), for TIME time units
# averaged from AVERAGE_FROM. The first cutoff is the reference (default 0,
# the study's bare law). For each pattern, force and cutoff it writes, over
# the seeds, the mean of Rg, Rg_a and Rg_p with its 95 % interval (Student
# t), and the difference from the reference paired by seed (the same seed
# gives the same pattern and the same switching history whatever the cutoff)
# with its 95 % interval, and whether the unpaired means agree (difference
# within the combined interval): DIR/cutoff.csv and a table on stdout.
#
# Defaults: SEEDS 4, JOBS 1, TIME 4000, AVERAGE_FROM 2000, CUTOFFS "0 0.02
# 0.05 0.4", FORCES "0.5 1 1.2 3 6", PATTERNS "core periphery uniform
# patches": 320 runs of about 6 s of CPU each on this project's machine.
# -x adds a --set to every run (the test tests/cli/cutoff_check.sh runs it
# on a 12 x 12 sheet for a few time units). -a only analyses the runs
# already in DIR. Needs the built anet (default ./build/anet).
set -eu

out=cutoff
seeds=4
jobs=1
time=4000.0
avg=2000.0
cutoffs="0 0.02 0.05 0.4"
forces="0.5 1 1.2 3 6"
patterns="core periphery uniform patches"
extra=
analyse_only=0
while [ $# -gt 0 ]; do
    case $1 in
    -a) analyse_only=1; shift ;;
    -o) out=$2; shift 2 ;;
    -s) seeds=$2; shift 2 ;;
    -j) jobs=$2; shift 2 ;;
    -T) time=$2; shift 2 ;;
    -A) avg=$2; shift 2 ;;
    -c) cutoffs=$2; shift 2 ;;
    -f) forces=$2; shift 2 ;;
    -p) patterns=$2; shift 2 ;;
    -x) extra="$extra $2"; shift 2 ;;
    --one) shift; break ;;
    -*) echo "cutoff_study.sh: unknown option $1" >&2; exit 2 ;;
    *) break ;;
    esac
done

# one run (called through xargs): DIR ANET SCENE PATTERN FORCE SEED CUTOFF TIME AVG EXTRA...
if [ "${1:-}" = --one-run ]; then
    shift
    dir=$1 anet=$2 scene=$3 pat=$4 f=$5 seed=$6 c=$7 t=$8 a=$9
    shift 9
    run=$dir/$pat.f$f.c$c.s$seed
    [ -f "$run/summary.csv" ] && exit 0 # resumable: a finished run is kept
    set -- --set "protocol=({ force = $f; time = $t; average_from = $a; })" \
        --set 'outputs={ summary = { file = "summary.csv"; every = 1.0; }; }' \
        --set "activity.seed=$seed" --set "activity.cutoff=$c" \
        --set dynamics.method=\"heun\" --set dynamics.dt=0.01 \
        --set dynamics.allow_unstable=true "$@"
    if ! "$anet" run "$scene" -o "$run.tmp" --quiet "$@" > "$run.log" 2>&1; then
        echo "cutoff_study.sh: $pat f=$f cutoff=$c seed $seed failed:" >&2
        cat "$run.log" >&2
        exit 255 # xargs stops
    fi
    rm -rf "$run"
    mv "$run.tmp" "$run"
    echo "$pat f=$f cutoff=$c seed $seed done"
    exit 0
fi

anet=${1:-./build/anet}
here=$(cd "$(dirname "$0")/.." && pwd)
for v in "$seeds" "$jobs"; do
    case $v in '' | *[!0-9]* | 0) echo "cutoff_study.sh: -s and -j need a whole number >= 1" >&2; exit 2 ;; esac
done
[ -x "$anet" ] || { echo "cutoff_study.sh: $anet: not an executable (build first)" >&2; exit 2; }
for p in $patterns; do
    [ -f "$here/scenes/sweep_$p.scene" ] ||
        { echo "cutoff_study.sh: no scene scenes/sweep_$p.scene for pattern '$p'" >&2; exit 2; }
done
mkdir -p "$out"
ref=${cutoffs%% *}

if [ $analyse_only = 0 ]; then
    for c in $cutoffs; do
        for p in $patterns; do
            for f in $forces; do
                k=1
                while [ $k -le "$seeds" ]; do
                    # shellcheck disable=SC2086
                    echo "$out" "$anet" "$here/scenes/sweep_$p.scene" "$p" "$f" "$k" "$c" "$time" "$avg" $extra
                    k=$((k + 1))
                done
            done
        done
    done > "$out/jobs.txt"
    # extra items are KEY=VALUE: each becomes a --set
    awk '{ s = $1; for (i = 2; i <= 9; i++) s = s " " $i
           for (i = 10; i <= NF; i++) s = s " --set " $i; print s }' "$out/jobs.txt" |
        xargs -P "$jobs" -L 1 sh "$0" --one --one-run
fi

# the rows: pattern,force,cutoff,seed,rg,rg_a,rg_p
for f in "$out"/*.s*/summary.csv; do
    [ -f "$f" ] || continue
    b=$(basename "$(dirname "$f")") # PATTERN.fF.cC.sS
    echo "$b" | sed 's/^\(.*\)\.f\(.*\)\.c\(.*\)\.s\([0-9]*\)$/\1 \2 \3 \4/' | {
        read -r p fo c s
        awk -F, -v p="$p" -v fo="$fo" -v c="$c" -v s="$s" \
            'NR == 2 { printf "%s,%s,%s,%s,%s,%s,%s\n", p, fo, c, s, $5, $7, $8 }' "$f"
    }
done > "$out/rows.csv"

awk -F, -v ref="$ref" '
BEGIN {
    # two-sided 95 % Student t quantiles, dof 1..10 (standard tables)
    split("12.706 4.303 3.182 2.776 2.571 2.447 2.365 2.306 2.262 2.228", tq, " ")
    nq = split("rg rg_a rg_p", qn, " ")
}
function tval(n) { return tq[n - 1 > 10 ? 10 : n - 1] }
{
    key = $1 SUBSEP $2 SUBSEP $3
    for (q = 1; q <= nq; q++) val[key, $4, q] = $(4 + q)
    seen[key, $4] = 1; cases[key] = 1; seedset[$4] = 1
}
END {
    print "pattern,force,cutoff,seeds,rg,rg_ci,rg_a,rg_a_ci,rg_p,rg_p_ci,d_rg,d_rg_ci,d_rg_a,d_rg_a_ci,d_rg_p,d_rg_p_ci,agrees"
    for (key in cases) {
        split(key, kk, SUBSEP)
        rkey = kk[1] SUBSEP kk[2] SUBSEP ref
        line = kk[1] "," kk[2] "," kk[3]
        n = 0
        for (s in seedset) if ((key, s) in seen) n++
        line = line "," n
        ok = "yes"
        dl = ""
        for (q = 1; q <= nq; q++) {
            m = 0; m2 = 0; dm = 0; dm2 = 0; np = 0; rm = 0; rm2 = 0; nr = 0
            for (s in seedset) {
                if ((key, s) in seen) { v = val[key, s, q]; m += v; m2 += v * v }
                if ((rkey, s) in seen) { v = val[rkey, s, q]; rm += v; rm2 += v * v; nr++ }
                if (((key, s) in seen) && ((rkey, s) in seen)) {
                    d = val[key, s, q] - val[rkey, s, q]; dm += d; dm2 += d * d; np++
                }
            }
            m /= n; var = n > 1 ? (m2 - n * m * m) / (n - 1) : 0
            ci = n > 1 ? tval(n) * sqrt(var > 0 ? var : 0) / sqrt(n) : 0
            line = line sprintf(",%.5g,%.3g", m, ci)
            if (np > 0) {
                dm /= np; dv = np > 1 ? (dm2 - np * dm * dm) / (np - 1) : 0
                dci = np > 1 ? tval(np) * sqrt(dv > 0 ? dv : 0) / sqrt(np) : 0
                dl = dl sprintf(",%.3g,%.3g", dm, dci)
                rm /= nr; rv = nr > 1 ? (rm2 - nr * rm * rm) / (nr - 1) : 0
                rci = nr > 1 ? tval(nr) * sqrt(rv > 0 ? rv : 0) / sqrt(nr) : 0
                if ((m - rm) ^ 2 > ci ^ 2 + rci ^ 2) ok = "no"
            } else {
                dl = dl ",,"
                ok = "-"
            }
        }
        print line dl "," ok
    }
}' "$out/rows.csv" | { IFS= read -r h; echo "$h"; sort -t, -k1,1 -k2,2g -k3,3g; } > "$out/cutoff.csv.tmp"
mv "$out/cutoff.csv.tmp" "$out/cutoff.csv"
awk -F, '{ printf "%-10s %-5s %-6s %-5s %-8s %-7s %-8s %-7s %-8s %-7s %-8s %-7s %s\n",
           $1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $17 }' "$out/cutoff.csv"
echo "wrote $out/cutoff.csv"
