#!/bin/sh
# mutations.sh [--full] [--only ID]: the mutation check (docs/architecture.md,
# "The mutation check"). Copies the committed tree (git archive HEAD) to
# ${TMPDIR:-/tmp}/anet-mutations, builds it, runs the suite once to see it
# pass, then for each small deliberate bug below: puts it in (a sed on one
# line, checked to have changed the file), rebuilds, runs the suite until
# the first failure (ctest --stop-on-failure) and puts the file back. A bug
# is "caught" when some test fails, "MISSED" when the whole suite passes.
# Prints one line a mutation and a summary; exits 1 if one was missed.
#
# The suite here leaves out the tests that run it again under
# instrumentation (sanitizers, valgrind, the fuzzing), which catch nothing
# the plain tests do not and take most of its time; --full keeps them.
# About 1 to 3 minutes a mutation on two cores. Run before each release.
set -eu
src=$(cd "$(dirname "$0")/.." && pwd)
full=0; only=
while [ $# -gt 0 ]; do
    case $1 in
    --full) full=1 ;;
    --only) only=$2; shift ;;
    *) echo "mutations.sh: unknown option '$1' (--full, --only ID)" >&2; exit 2 ;;
    esac
    shift
done
work=${TMPDIR:-/tmp}/anet-mutations
rm -rf "$work"
mkdir -p "$work/tree"
git -C "$src" archive HEAD | tar -x -C "$work/tree"
exclude='^(sanitizers|valgrind|cli_fuzz_short)$'
[ "$full" = 1 ] && exclude='^$'
build() {
    cmake --build "$work/build" -j2 > "$work/build.log" 2>&1
}
suite() { # the log's name; 0 if every test passed
    (cd "$work/build" && ctest -j2 --stop-on-failure -E "$exclude" > "$work/$1.log" 2>&1)
}
cmake -S "$work/tree" -B "$work/build" > "$work/configure.log" 2>&1 \
    || { cat "$work/configure.log"; exit 1; }
build || { tail -n 30 "$work/build.log"; exit 1; }
if [ -z "$only" ]; then
    suite baseline || {
        grep -E 'Failed|\*\*\*' "$work/baseline.log" | head
        echo "mutations.sh: the unmutated suite fails: fix that first" >&2
        exit 1
    }
    echo "mutations.sh: the unmutated tree passes"
fi
caught=0; missed=0; list=
# mutate ID FILE SED WHAT: one deliberate bug
mutate() {
    id=$1; file=$work/tree/$2; expr=$3; what=$4
    [ -z "$only" ] || [ "$only" = "$id" ] || return 0
    cp "$file" "$work/orig"
    sed -i "$expr" "$file"
    if cmp -s "$file" "$work/orig"; then
        echo "mutations.sh: $id: the sed changed nothing in $2 (the list is out of date)" >&2
        exit 1
    fi
    if ! build; then
        echo "mutations.sh: $id: does not build: $(grep -m1 'error' "$work/build.log")" >&2
        cp "$work/orig" "$file"
        exit 1
    fi
    if suite "$id"; then
        missed=$((missed + 1)); list="$list $id"
        echo "MISSED  $id: $what"
    else
        caught=$((caught + 1))
        first=$(grep -m1 -E '\*\*\*(Failed|Timeout|Exception)|Failed  ' "$work/$id.log" |
                sed 's/.*Test *#[0-9]*: \([^ ]*\).*/\1/')
        echo "caught  $id: $what (first failing: $first)"
    fi
    cp "$work/orig" "$file"
}

# the physics
mutate force src/sim/sim.c 's/= \(f\|sim->force\) \* anet_switching_weight/= 1.02 * \1 * anet_switching_weight/' \
    "active force x1.02"
mutate rate src/sim/switching.c 's/-expm1(-desc->dt \/ desc->tau)/-expm1(-1.05 * desc->dt \/ desc->tau)/' \
    "switching rate x1.05"
mutate p_on src/sim/switching.c 's/sw->q_off = desc->p_on \* leave;/sw->q_off = (desc->p_on + 0.02) * leave;/' \
    "stationary P + 0.02"
mutate mean_field src/sim/switching.c 's/        return sw->d.p_on;/        return 1.0;/' \
    "mean field with f instead of P f"
mutate rg src/sim/observables.c 's|\*rg = sqrt((sa + sp) / n);|*rg = sqrt((sa + sp) / (n - 1));|' \
    "Rg over N - 1"
mutate heun_full src/sim/stepper.c 's/\.gx = kx, \.gy = ky, \.a = 0\.5 \* dt, \.c = 0\.5 \* dt}/.gx = kx, .gy = ky, .a = 0.0, .c = dt}/' \
    "heun-full made first order"
mutate rk4 src/sim/stepper.c 's|\.a = dt / 6\.0, \.c = dt / 6\.0}|.a = dt / 6.1, .c = dt / 6.0}|' \
    "rk4 weights perturbed"
mutate adaptive src/sim/stepper.c 's/? desc->tolerance : ADAPTIVE_TOL/? 10.0 * desc->tolerance : ADAPTIVE_TOL/' \
    "adaptive tolerance 10x looser"
mutate lambda src/sim/hessian.c 's/    \*lambda = theta;/    *lambda = 1.05 * theta;/' \
    "lambda_max x1.05"
mutate dilution src/sim/lattice.c 's/if (u >= keep \&\& lat->slot_kept\[s\])/if (u >= keep * 1.002 \&\& lat->slot_kept[s])/' \
    "dilution keeps 0.2 % more bonds"
# what a user sees
mutate on_colour src/scene/scene.h 's/#define ANET_SCENE_ON_COLOR         "#d91a1a"/#define ANET_SCENE_ON_COLOR         "#cc1a1a"/' \
    "default ON colour #d91a1a -> #cc1a1a"
mutate shift src/render/render.c 's/gl->Uniform2f(p->u_center, 0\.5f \* (float)r->width,/gl->Uniform2f(p->u_center, 0.5f * (float)r->width + 1.0f,/' \
    "every link drawn one pixel to the right"
mutate threshold_11 src/compare/compare.c 's/MAX_YIQ_DELTA \* o\.threshold \* o\.threshold;/MAX_YIQ_DELTA * o.threshold * o.threshold * 1.21;/' \
    "compare threshold 1.1x looser"
mutate threshold_2 src/compare/compare.c 's/MAX_YIQ_DELTA \* o\.threshold \* o\.threshold;/MAX_YIQ_DELTA * o.threshold * o.threshold * 4.0;/' \
    "compare threshold 2x looser"
mutate frame src/io/movie.c 's/    memcpy(m->slot\[tail\], rgba, m->slot_bytes);/    static int drop; if (drop++ == 3) return ANET_OK; memcpy(m->slot[tail], rgba, m->slot_bytes);/' \
    "a dropped movie frame"
mutate time_base src/io/movie.c 's/enc->time_base = (AVRational){1, desc->fps};/enc->time_base = (AVRational){1, desc->fps + 1};/' \
    "a wrong movie time base"

echo "mutations.sh: $caught caught, $missed missed${list:+ (}${list# }${list:+)}"
[ "$missed" = 0 ]
